"""The console's microphone button in Debian's Chromium: a fake capture device plays an espeak-ng
recording, the page posts it to /api/speech and puts the transcript in the turn box, unsent."""

from __future__ import annotations

import io
import shutil
from pathlib import Path

import numpy as np
import pytest

CHROMIUM = "/usr/bin/chromium"
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", "--no-first-run",
        "--use-fake-ui-for-media-stream", "--use-fake-device-for-media-stream"]

pytestmark = pytest.mark.skipif(not Path(CHROMIUM).exists() or shutil.which("espeak-ng") is None,
                                reason="needs Debian's chromium and espeak-ng")


def _recording(path: Path) -> Path:
    """espeak-ng's words with a second of silence on each side, as Chromium's fake microphone plays it."""
    import soundfile as sf

    from ambinav.speech.audio import decode_audio
    from ambinav.speech.tts import espeak

    a = decode_audio(espeak("Please go to the chair.", "en-us+f2", 150))
    z = np.zeros(16000, np.float32)
    buf = io.BytesIO()
    sf.write(buf, np.concatenate([z, a.samples, z, z]), 16000, format="WAV", subtype="PCM_16")
    path.write_bytes(buf.getvalue())
    return path


def test_microphone_button_fills_the_turn_box(served, token, tmp_path):
    from playwright.sync_api import expect, sync_playwright

    wav = _recording(tmp_path / "turn.wav")
    with sync_playwright() as p:
        ctx = p.chromium.launch_persistent_context(
            str(tmp_path / "profile"), executable_path=CHROMIUM, headless=True,
            args=ARGS + [f"--use-file-for-fake-audio-capture={wav}%noloop"], permissions=["microphone"])
        try:
            page = ctx.new_page()
            errors = []
            page.on("pageerror", lambda e: errors.append(str(e)))
            page.goto(f"{served.url}/#token={token}")
            served.wait_ready()
            mic = page.locator("[data-testid=mic]")
            expect(mic).to_be_enabled(timeout=20000)
            before = len(served.client.get("/api/dialogues").json())
            mic.click()
            expect(page.locator("[data-testid=mic-note]")).to_contain_text("Listening", timeout=10000)
            page.wait_for_timeout(3500)  # the recording plays for about three seconds
            mic.click()
            expect(page.locator("[data-testid=mic-note]")).to_contain_text("Heard", timeout=30000)
            text = page.input_value("[data-testid=say]")
            assert "chair" in text.split(), text
            assert len(served.client.get("/api/dialogues").json()) == before  # shown, not sent
            assert not errors, errors
        finally:
            ctx.close()
