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


def test_noise_floor_fills_digital_silence():
    import numpy as np

    from ambinav.speech.audio import Audio, pad
    from ambinav.speech.sphinx import FLOOR_DB, noise_floor

    rng = np.random.default_rng(1)
    speech = Audio((0.1 * rng.standard_normal(16000)).astype(np.float32), 16000)
    padded = pad(speech)
    out = noise_floor(padded)
    quiet = out.samples[:4000]  # the padding: digital zeros before
    assert np.all(padded.samples[:4000] == 0) and np.all(quiet != 0)
    level = 10 * np.log10(np.mean(speech.samples ** 2) / np.mean(quiet ** 2))
    assert abs(level - FLOOR_DB) < 1.0
    assert np.array_equal(out.samples, noise_floor(padded).samples)  # the same recording decodes the same way


def test_answer_sentences_expect_the_offered_choices():
    from ambinav.speech.vocab import answer_forms, answer_sentences

    assert answer_forms("a black one") == ["a black one", "the black one", "black"]
    assert answer_forms("one by t1") == ["one by t one", "the one by t one"]
    assert answer_forms("a1") == ["a one"]
    assert "on the left" in answer_forms("the one on the left")
    said = answer_sentences(["a black one", "the one on the left"], ["c8"], n=200)
    assert len(said) == 200 and any("c eight" in s for s in said)
    assert sum(s.endswith("black one") for s in said) > 10


@needs_espeak
def test_the_question_s_model_hears_its_answers(sphinx, spoken, omap):
    from ambinav.dialogue.session import DialogueSession
    from ambinav.speech.stt import expected_answers

    s = DialogueSession(omap, "map")
    assert expected_answers(s.ctx) == ([], [])  # nothing asked yet: the map's own model
    s.turn("go to the chair")
    labels, ids = expected_answers(s.ctx)
    assert labels and labels == [c["label"] for c in s.ctx.resolutions[-1].choices]
    said = answer_forms_of(labels[-1])
    tr = sphinx.transcribe(decode_audio(spoken(said, "en-us+m1")), s.ctx)
    assert tr.context and word_errors(said, tr.raw)[0] == 0, tr.raw
    assert tr.confidence is not None and 0.0 < tr.confidence <= 1.0
    plain = sphinx.transcribe(decode_audio(spoken("go to the chair")), None)
    assert not plain.context


def answer_forms_of(label: str) -> str:
    return label.replace("a ", "the ", 1) if label.startswith("a ") else label


def test_unsure_marks_low_confidence_and_answers_about_other_objects(omap):
    from ambinav.dialogue.session import DialogueSession
    from ambinav.speech.service import UNSURE_BELOW, unsure
    from ambinav.speech.stt import Transcript

    s = DialogueSession(omap, "map")
    s.turn("go to the chair")
    sure = UNSURE_BELOW * 10
    assert not unsure(Transcript("the one by the door", "", "sphinx", confidence=sure), omap, s.ctx)
    assert unsure(Transcript("the one by the door", "", "sphinx", confidence=UNSURE_BELOW / 2), omap, s.ctx)
    assert unsure(Transcript("go to the sofa", "", "sphinx", confidence=sure), omap, s.ctx)  # no chair is a sofa
    assert not unsure(Transcript("go to the sofa", "", "sphinx", confidence=sure), omap, None)


def test_context_models_are_cached_and_pruned(omap, tmp_path, monkeypatch):
    from ambinav.speech import lm

    monkeypatch.setattr(lm, "MAX_CONTEXT_MODELS", 2)
    paths = [lm.context_model(omap, [f"the {c} one"] * 50, tmp_path) for c in ("red", "black", "blue")]
    assert paths[2].is_file() and lm.context_model(omap, ["the blue one"] * 50, tmp_path) == paths[2]
    assert len(list(paths[0].parent.glob("context-*.lm"))) == 2 and not list(paths[0].parent.glob("*.tmp*"))
    assert not paths[0].is_file() and paths[1].is_file()  # the oldest went first
