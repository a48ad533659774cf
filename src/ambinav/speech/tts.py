"""Text to speech for the robot's replies: espeak-ng, an OpenAI-compatible /v1/audio/speech, or none.

    wav = synthesize("Which chair do you mean?", "espeak")          # WAV bytes
    speak("Which chair do you mean?", "espeak:en-us+f2")            # plays it when a sound device exists
    synthesize("Hello", "openai:tts-1")                             # model strings as for the VLM

Backend strings: ``none``; ``espeak`` or ``espeak:VOICE`` (``espeak-ng -v VOICE``, e.g. ``en-gb``,
``en-us+f2``); any VLM model string (``openai:tts-1``, ``http://127.0.0.1:8000/v1#kokoro``) for a
``/v1/audio/speech`` endpoint, voice from AMBINAV_TTS_VOICE (default ``alloy``).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from pathlib import Path

from ambinav.errors import AmbinavError, InputError

ESPEAK = "espeak-ng"


def synthesize(text: str, backend: str = "espeak", speed: int = 165) -> bytes:
    """WAV bytes of ``text`` spoken by ``backend``; empty bytes for ``none`` or empty text."""
    backend = (backend or "none").strip()
    text = " ".join(str(text).split())
    if backend == "none" or not text:
        return b""
    name, _, voice = backend.partition(":")
    if name == "espeak":
        return espeak(text, voice or "en-us", speed)
    if ":" in backend or backend.startswith(("http://", "https://")):
        return remote_speech(text, backend)
    raise InputError(f"unknown text-to-speech backend {backend!r}; choose none, espeak[:VOICE] "
                     "or a model string such as openai:tts-1.")


def espeak(text: str, voice: str = "en-us", speed: int = 165, pitch: int | None = None) -> bytes:
    """espeak-ng's WAV (22050 Hz mono) for ``text``; the text goes on stdin, never on the command line."""
    exe = shutil.which(ESPEAK)
    if exe is None:
        raise AmbinavError("espeak-ng is not installed (Debian: apt-get install espeak-ng); "
                           "use --tts none to stay silent.")
    cmd = [exe, "-v", voice, "-s", str(int(speed)), "--stdout"]
    if pitch is not None:
        cmd += ["-p", str(int(pitch))]
    out = subprocess.run(cmd, input=text.encode("utf-8"), capture_output=True, timeout=60)
    if out.returncode != 0 or not out.stdout.startswith(b"RIFF"):
        err = out.stderr.decode("utf-8", "replace").strip().splitlines()
        raise InputError(f"espeak-ng could not speak with voice {voice!r}"
                         + (f" ({err[-1].rstrip(' .')})." if err else "."))
    return _fix_stream_header(out.stdout)


def _fix_stream_header(wav: bytes) -> bytes:
    """espeak-ng writes a streaming header with 0xFFFFFFFF sizes; put the real sizes in."""
    if len(wav) < 44 or wav[:4] != b"RIFF":
        return wav
    data_at = wav.find(b"data", 12)
    if data_at < 0:
        return wav
    body = len(wav) - (data_at + 8)
    return (wav[:4] + (len(wav) - 8).to_bytes(4, "little") + wav[8:data_at + 4]
            + body.to_bytes(4, "little") + wav[data_at + 8:])


def remote_speech(text: str, spec: str, timeout: float = 30.0) -> bytes:
    """WAV from an OpenAI-compatible ``/v1/audio/speech`` endpoint."""
    import openai

    from ambinav.vlm.models import parse_model

    ep = parse_model(spec)
    kwargs = {"api_key": ep.api_key, "timeout": timeout, "max_retries": 1}
    if ep.base_url:
        kwargs["base_url"] = ep.base_url
    client = openai.OpenAI(**kwargs)
    try:
        resp = client.audio.speech.create(model=ep.model, input=text, response_format="wav",
                                          voice=os.environ.get("AMBINAV_TTS_VOICE", "alloy"))
    except openai.APIStatusError as e:
        raise AmbinavError(f"the speech service {ep.label} answered HTTP {e.status_code}.") from None
    except openai.APIError as e:
        raise AmbinavError(f"the speech service {ep.label} failed ({e.__class__.__name__}).") from None
    data = resp.read() if hasattr(resp, "read") else bytes(resp.content)
    if not data:
        raise AmbinavError(f"the speech service {ep.label} returned no audio.")
    return data


def sound_device() -> bool:
    """True when this machine has a sound card to play or record on."""
    return Path("/dev/snd").is_dir() or bool(os.environ.get("PULSE_SERVER"))


def play(wav: bytes) -> bool:
    """Play WAV bytes with sox's ``play``; False (silently) when there is no device or player."""
    exe = shutil.which("play")
    if not wav or exe is None or not sound_device():
        return False
    with tempfile.NamedTemporaryFile(suffix=".wav") as f:
        f.write(wav)
        f.flush()
        subprocess.run([exe, "-q", f.name], capture_output=True, timeout=120)
    return True


def speak(text: str, backend: str = "espeak", save: str | Path | None = None) -> bytes:
    """Say ``text`` aloud (when a sound device exists) and return the WAV; ``save`` writes it too."""
    wav = synthesize(text, backend)
    if wav and save is not None:
        Path(save).write_bytes(wav)
    play(wav)
    return wav
