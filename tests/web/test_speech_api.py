"""POST /api/speech over real HTTP: a spoken turn comes back as text to edit; nothing is sent."""

from __future__ import annotations

import shutil

import pytest

pytestmark = pytest.mark.skipif(shutil.which("espeak-ng") is None, reason="espeak-ng is not installed")


def test_speech_is_transcribed_not_sent(served):
    from ambinav.speech.tts import espeak

    c = served.client
    served.wait_ready()
    wav = espeak("Please go to the chair.", "en-us+f2", 150)
    assert len(wav) > 16 * 1024  # larger than the other routes' body limit
    r = c.post("/api/speech", content=wav, headers={**served.auth, "Content-Type": "audio/wav"})
    assert r.status_code == 200, r.text
    out = r.json()
    assert out["ok"] and "chair" in out["text"].split(), out
    assert c.get("/api/dialogues").json() == [] or all(
        "please go to the chair" not in str(d).lower() for d in c.get("/api/dialogues").json())


def test_speech_needs_the_token_and_says_when_it_hears_nothing(served):
    c = served.client
    assert c.post("/api/speech", content=b"RIFF").status_code == 401
    out = c.post("/api/speech", content=b"", headers=served.auth).json()
    assert out["ok"] is False and out["message"].startswith("I did not catch that")
    r = c.post("/api/speech", content=b"\0" * (5 * 1024 * 1024), headers=served.auth)
    assert r.status_code == 413


def test_speech_in_a_dialogue_expects_answers_to_the_robot_s_question(served):
    from ambinav.speech.tts import espeak
    from ambinav.speech.wer import word_errors

    c = served.client
    served.wait_ready()
    did = c.post("/api/dialogues", headers=served.auth).json()["id"]
    r = c.post(f"/api/dialogues/{did}/turns", json={"text": "Please go to the chair."}, headers=served.auth)
    assert r.status_code == 200, r.text
    label = r.json()["resolution"]["choices"][0]["label"]  # "a blue one"
    wav = espeak(label, "en-us+f2", 150)
    heard = c.post(f"/api/speech?dialogue={did}", content=wav, headers={**served.auth, "Content-Type": "audio/wav"})
    out = heard.json()
    assert r.json()["resolution"]["question"]  # the robot asked which chair
    assert out["ok"] and out["context"] is True and isinstance(out["unsure"], bool), out
    assert word_errors(label, out["raw"])[0] == 0, (label, out)
    plain = c.post("/api/speech?dialogue=nope", content=wav, headers={**served.auth, "Content-Type": "audio/wav"})
    assert plain.json()["context"] is False  # an unknown dialogue: the map's own model
