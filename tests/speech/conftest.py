"""Fixtures of the speech tests: real espeak-ng audio and a hand-laid meeting room map."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
MAP = ROOT / "tests" / "grounding" / "corpus" / "meeting-room-1.json"

needs_espeak = pytest.mark.skipif(shutil.which("espeak-ng") is None, reason="espeak-ng is not installed")


@pytest.fixture(scope="session")
def omap():
    from ambinav.mapping.objectmap import ObjectMap

    return ObjectMap.load(MAP)


@pytest.fixture(scope="session")
def speech_cache(tmp_path_factory) -> Path:
    """One domain-model cache for the session (a model takes about a second to build)."""
    return tmp_path_factory.mktemp("speech-models")


@pytest.fixture(scope="session")
def spoken():
    """``spoken(text, voice="en-us+f2", speed=150) -> WAV bytes`` from espeak-ng, memoised."""
    from ambinav.speech.tts import espeak

    memo: dict = {}

    def make(text: str, voice: str = "en-us+f2", speed: int = 150) -> bytes:
        key = (text, voice, speed)
        if key not in memo:
            memo[key] = espeak(text, voice, speed)
        return memo[key]

    return make
