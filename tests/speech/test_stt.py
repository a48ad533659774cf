"""Speech to text on real espeak-ng audio: the domain model, ids, map changes, remote endpoints."""

from __future__ import annotations

import json

import pytest
from tests.speech.conftest import needs_espeak

from ambinav.errors import AmbinavError, InputError
from ambinav.speech.audio import decode_audio
from ambinav.speech.stt import join_ids, make_stt
from ambinav.speech.wer import word_errors


@pytest.fixture(scope="module")
def sphinx(omap, speech_cache):
    from ambinav.speech.sphinx import SphinxSTT

    return SphinxSTT(omap=omap, cache_dir=speech_cache)


@needs_espeak
@pytest.mark.parametrize("said", ["Please go to the chair.", "Go to the chair closest to the whiteboard",
                                  "The one closest to you."])
def test_domain_model_hears_commands(sphinx, spoken, said):
    tr = sphinx.transcribe(decode_audio(spoken(said)))
    errors, words = word_errors(said, tr.raw)
    assert errors <= 1, tr.raw
    assert tr.engine == "sphinx" and tr.audio["seconds"] > 0.5


@needs_espeak
def test_spoken_ids_come_back_as_map_ids(sphinx, spoken):
    tr = sphinx.transcribe(decode_audio(spoken("go to c eight")))
    assert tr.text == "go to c8", tr.raw


def test_join_ids(omap):
    assert join_ids("go to c eight", omap) == "go to c8"
    assert join_ids("the one", omap) == "the one"


@needs_espeak
def test_domain_model_follows_the_map(sphinx, spoken, omap):
    from ambinav.mapping.objectmap import ObjectMap

    before = sphinx.model
    d = omap.to_dict()
    d["objects"].append({"id": "piano1", "category": "piano", "center": [1.0, 1.0, 0.5]})
    sphinx.set_map(ObjectMap.from_dict(d))
    try:
        assert sphinx.model != before
        tr = sphinx.transcribe(decode_audio(spoken("go to the piano")))
        assert "piano" in tr.raw.split(), tr.raw
    finally:
        sphinx.set_map(omap)
    assert sphinx.model == before


def test_unknown_backend():
    with pytest.raises(InputError, match="unknown speech-to-text backend"):
        make_stt("nonsense")


def test_faster_whisper_needs_a_directory(tmp_path):
    with pytest.raises(InputError, match="model directory"):
        make_stt(f"faster-whisper:{tmp_path / 'missing'}")


@needs_espeak
def test_remote_transcription_endpoint(httpserver, spoken, omap):
    httpserver.expect_request("/v1/audio/transcriptions", method="POST").respond_with_json(
        {"text": "Go to C 8, please."})
    stt = make_stt(f"{httpserver.url_for('/v1')}#whisper-1", omap)
    tr = stt.transcribe(decode_audio(spoken("go to c eight please")))
    assert tr.text == "go to c8 please" and tr.raw == "Go to C 8, please."
    req = httpserver.log[0][0]
    assert b"whisper-1" in req.get_data() and b"RIFF" in req.get_data()  # multipart with the WAV


@needs_espeak
def test_remote_failure_is_one_sentence(httpserver, spoken):
    httpserver.expect_request("/v1/audio/transcriptions").respond_with_data(
        json.dumps({"error": {"message": "down"}}), status=503, content_type="application/json")
    stt = make_stt(f"{httpserver.url_for('/v1')}#whisper-1")
    with pytest.raises(AmbinavError, match="HTTP 503"):
        stt.transcribe(decode_audio(spoken("go to the chair")))


def test_pronunciations_for_words_the_dictionary_lacks(tmp_path):
    from ambinav.speech.pronounce import cmudict, non_rhotic, pronounce, write_dictionary

    assert pronounce("chair") == cmudict()["chair"]
    assert pronounce("c12").startswith(cmudict()["c"])  # letters and digits spoken apart
    assert pronounce("bookshelfs").startswith(cmudict()["book"])  # the longest dictionary prefix
    assert pronounce("zorbix")  # letter-to-sound when nothing fits
    assert non_rhotic("CH EH R") == "CH EH AH" and non_rhotic("R EH D") == "R EH D"
    lines = write_dictionary(["chair", "red"], tmp_path / "d.dict").read_text().splitlines()
    assert lines == ["chair CH EH R", "chair(2) CH EH AH", "red R EH D"]


def test_word_errors_normalise_spelling_and_numbers():
    assert word_errors("Go to C 8, the grey one.", "go to c eight the gray one") == (0, 7)
    assert word_errors("the red chair", "the chair") == (1, 3)
    assert word_errors("the chair", "the red chair") == (1, 2)
    assert word_errors("", "noise") == (1, 0)
