"""What callers get: transcripts to show, "I did not catch that", the CLI, chat --voice, TTS."""

from __future__ import annotations

import io
import subprocess
import sys

import numpy as np
import pytest
import soundfile as sf
from tests.speech.conftest import MAP, ROOT, needs_espeak

from ambinav.speech.service import transcribe_for_dialogue
from ambinav.speech.tts import synthesize
from ambinav.speech.wer import word_errors

AMBINAV = [sys.executable, "-m", "ambinav.cli"]


@needs_espeak
def test_transcribe_for_dialogue(spoken, omap):
    out = transcribe_for_dialogue(spoken("go to the red chair"), omap)
    assert out["ok"] and out["text"] == "go to the red chair" and out["unknown"] == []
    assert isinstance(out["unsure"], bool) and 0.0 < out["confidence"] <= 1.0 and out["context"] is False


def test_bad_audio_is_a_message_not_an_error(omap):
    out = transcribe_for_dialogue(b"", omap)
    assert out == {"ok": False, "text": "", "message": "I did not catch that: the recording is empty.",
                   "engine": "sphinx"}


@needs_espeak
def test_espeak_wav_is_well_formed():
    wav = synthesize("Which chair do you mean?", "espeak:en-gb")
    info = sf.info(io.BytesIO(wav))
    assert info.samplerate == 22050 and 1.0 < info.duration < 4.0
    assert int.from_bytes(wav[4:8], "little") == len(wav) - 8  # real sizes, not a stream header
    assert synthesize("anything", "none") == b""


def test_remote_speech_endpoint(httpserver):
    buf = io.BytesIO()
    sf.write(buf, np.zeros(1600, np.float32), 16000, format="WAV")
    httpserver.expect_request("/v1/audio/speech", method="POST").respond_with_data(
        buf.getvalue(), content_type="audio/wav")
    wav = synthesize("hello", f"{httpserver.url_for('/v1')}#tts-1")
    assert wav == buf.getvalue()
    assert b'"input":"hello"' in httpserver.log[0][0].get_data().replace(b" ", b"")


@needs_espeak
def test_transcribe_command(spoken, tmp_path):
    (tmp_path / "turn.wav").write_bytes(spoken("the one closest to you"))
    (tmp_path / "silent.wav").write_bytes(_silence())
    ok = subprocess.run(AMBINAV + ["transcribe", str(tmp_path / "turn.wav"), "--map", str(MAP)],
                        capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert ok.returncode == 0, ok.stderr
    assert word_errors("the one closest to you", ok.stdout)[0] <= 1
    bad = subprocess.run(AMBINAV + ["transcribe", str(tmp_path / "silent.wav")],
                         capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert bad.returncode == 2
    assert bad.stderr.strip() == "error: I did not catch that: the recording is silent."


def test_transcribe_checks_the_backend_before_the_files(tmp_path):
    (tmp_path / "notes.wav").write_text("not a recording\n" * 20)
    for f in (tmp_path / "notes.wav", tmp_path / "missing.wav"):
        p = subprocess.run(AMBINAV + ["transcribe", "--stt", "nope", str(f)],
                           capture_output=True, text=True, cwd=ROOT, timeout=60)
        assert p.returncode == 2, p.stderr
        assert p.stderr.strip().startswith("error: unknown speech-to-text backend 'nope'"), p.stderr
    p = subprocess.run(AMBINAV + ["transcribe", str(tmp_path / "notes.wav")],
                       capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert p.returncode == 2 and "not audio I can read" in p.stderr
    assert p.stderr.strip().endswith(").") and ".)." not in p.stderr


def _silence() -> bytes:
    buf = io.BytesIO()
    sf.write(buf, np.zeros(16000, np.float32), 16000, format="WAV")
    return buf.getvalue()


@needs_espeak
def test_chat_voice_shows_each_transcript_and_skips_bad_turns(spoken, tmp_path):
    files = []
    for i, (text, voice) in enumerate([("go to the red chair", "en-us+f2"), (None, None),
                                       ("the one closest to you", "en-us+f2")]):
        f = tmp_path / f"turn{i}.wav"
        f.write_bytes(spoken(text, voice) if text else _silence())
        files += ["--wav", str(f)]
    out = subprocess.run(AMBINAV + ["chat", "--map", str(MAP), "--voice", "--tts", "none", *files],
                         capture_output=True, text=True, cwd=ROOT, timeout=180, stdin=subprocess.DEVNULL)
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    heard = [ln for ln in lines if ln.startswith("heard: ")]
    assert heard[0] == "heard: go to the red chair"
    assert any(ln.startswith("I did not catch that") for ln in lines)
    assert "target=c5" in out.stdout, out.stdout


def test_voice_without_device_or_files(omap):
    from ambinav.errors import AmbinavError
    from ambinav.speech.tts import sound_device
    from ambinav.speech.voice import VoiceTurns

    if sound_device():
        pytest.skip("this machine has a sound device")
    with pytest.raises(AmbinavError, match="--wav"):
        VoiceTurns(omap)


@needs_espeak
def test_heard_turn_can_be_corrected_before_it_is_sent(spoken, omap, tmp_path):
    from ambinav.speech.voice import VoiceTurns

    for i, text in enumerate(["go to the red chair", "the one closest to you"]):
        (tmp_path / f"t{i}.wav").write_bytes(spoken(text))
    shown, answers = [], iter(["", "the one by the whiteboard"])
    turns = VoiceTurns(omap, wavs=[tmp_path / "t0.wav", tmp_path / "t1.wav"], tts="none",
                       echo=shown.append, ask=lambda prompt: next(answers), interactive=True)
    assert turns.read() == "go to the red chair"  # Enter sends what was heard
    assert turns.read() == "the one by the whiteboard"  # typing replaces it
    assert [s for s in shown if s.startswith("heard: ")] == ["heard: go to the red chair",
                                                            "heard: the one closest to you"]
    with pytest.raises(EOFError):
        turns.read()
