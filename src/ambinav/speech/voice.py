"""Spoken turns for ``ambinav chat --voice``: push-to-talk on the microphone, or WAV files.

    turns = VoiceTurns(omap, wavs=[Path("turn1.wav"), Path("turn2.wav")], tts="espeak",
                       context=lambda: session.ctx)   # expect answers to the robot's last question
    text = turns.read("you> ")          # shows what was heard; Enter sends it, typing replaces it
    turns.say("Which chair do you mean?")

A transcript is always shown before it is sent, and at a terminal it can be corrected first.
Recordings that hold no speech print "I did not catch that: ..." and ask again.
"""

from __future__ import annotations

import shutil
import signal
import subprocess
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path

from ambinav.errors import AmbinavError
from ambinav.mapping.objectmap import ObjectMap
from ambinav.speech.service import transcribe_for_dialogue
from ambinav.speech.tts import sound_device, speak


class VoiceTurns:
    """Where chat's turns come from when it listens; ``read`` raises EOFError at the end."""

    def __init__(self, omap: ObjectMap, stt: str = "sphinx", wavs: list[Path] | None = None,
                 tts: str = "espeak", echo: Callable[[str], None] = print,
                 ask: Callable[[str], str] = input, interactive: bool | None = None,
                 context: Callable[[], object] | None = None):
        self.omap, self.stt, self.tts = omap, stt, tts
        self.context = context  # -> the dialogue's current DialogueContext
        self.wavs = list(wavs or [])
        self.from_files = bool(self.wavs)  # files given: the dialogue ends with the last one
        self.echo, self.ask = echo, ask
        self.interactive = sys.stdin.isatty() if interactive is None else interactive
        if not self.wavs and not (sound_device() and shutil.which("rec")):
            raise AmbinavError("no sound device to record from; give recordings with --wav FILE.")

    def read(self, prompt: str = "you> ") -> str:
        while True:
            audio = self._next_recording(prompt)
            if isinstance(audio, str):  # typed instead of spoken
                return audio
            data, name = audio
            ctx = self.context() if self.context is not None else None
            out = transcribe_for_dialogue(data, self.omap, self.stt, name, context=ctx)
            if not out["ok"]:
                self.echo(out["message"])
                self.say("I did not catch that.")
                continue
            note = f"  (not understood: {', '.join(out['unknown'])})" if out["unknown"] else ""
            if out.get("unsure") and not note:
                note = "  (not sure I heard that right)"
            self.echo(f"heard: {out['text']}{note}")
            if not self.interactive:
                return out["text"]
            edit = self.ask("Enter to send, or type the words you said: ").strip()
            return edit or out["text"]

    def say(self, text: str) -> None:
        if self.tts != "none" and text.strip():
            try:
                speak(text, self.tts)
            except AmbinavError as e:  # a missing voice must not end the dialogue
                self.echo(f"(not spoken: {e})")
                self.tts = "none"

    def _next_recording(self, prompt: str) -> tuple[bytes, str] | str:
        if self.wavs:
            path = self.wavs.pop(0)
            self.echo(f"{prompt}[{path}]")
            if not path.is_file():
                raise AmbinavError(f"{path}: no such audio file.")
            return path.read_bytes(), str(path)
        if self.from_files:
            raise EOFError
        typed = self.ask(f"{prompt}(Enter to talk, or type) ").strip()
        if typed:
            return typed
        return record_push_to_talk(self.ask), "the recording"


def record_push_to_talk(ask: Callable[[str], str] = input, max_seconds: float = 30.0) -> bytes:
    """Record 16 kHz mono WAV with sox's ``rec`` until Enter is pressed again."""
    exe = shutil.which("rec")
    if exe is None:
        raise AmbinavError("sox's rec is not installed (Debian: apt-get install sox).")
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "turn.wav"
        proc = subprocess.Popen([exe, "-q", "-c", "1", "-r", "16000", "-b", "16", str(out),
                                 "trim", "0", str(max_seconds)],
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        try:
            ask("listening... Enter to stop ")
        finally:
            proc.send_signal(signal.SIGINT)  # sox finishes the WAV header on SIGINT
            proc.wait(timeout=10)
        return out.read_bytes() if out.is_file() else b""
