"""One call for the places that take speech (console /api/speech, chat --voice, transcribe).

    out = transcribe_for_dialogue(Path("turn.wav").read_bytes(), omap)
    out["ok"], out["text"]        # True, 'the one by the door'
    # or {"ok": False, "message": "I did not catch that: the recording is silent.", ...}

The transcript is never sent to the dialogue from here: callers show it (editable) and the user
sends it, so a garbled transcript cannot choose an object unseen. ``unknown`` lists the words the
map's parser would not understand, for the caller to highlight; ``unsure`` says the engine's own
confidence was low (or words were not understood), and the message then asks to check the words.
``context`` (the dialogue's DialogueContext) lets the recogniser expect answers to the robot's
last question.
"""

from __future__ import annotations

import os
import threading

from ambinav.errors import InputError
from ambinav.mapping.objectmap import ObjectMap
from ambinav.speech.audio import SpeechError, decode_audio
from ambinav.speech.stt import SpeechToText, Transcript, make_stt

# PocketSphinx's posterior of the words. On the development set 0.003 marks 37 % of the turns
# with a recognition error and 6 % of the correct ones (0.01: 55 % and 20 %).
UNSURE_BELOW = 0.003
_ENGINES: dict[str, SpeechToText] = {}
_LOCK = threading.Lock()


def stt_from_env() -> str:
    """The backend the console uses: AMBINAV_STT (read per request), else ``sphinx``."""
    return os.environ.get("AMBINAV_STT", "").strip() or "sphinx"


def engine(spec: str = "sphinx", omap: ObjectMap | None = None) -> SpeechToText:
    """A shared backend per name, pointed at ``omap`` (its domain model follows the map)."""
    with _LOCK:
        if spec not in _ENGINES:
            _ENGINES[spec] = make_stt(spec, omap)
        stt = _ENGINES[spec]
    stt.set_map(omap)
    return stt


def transcribe_for_dialogue(audio_bytes: bytes, omap: ObjectMap | None, stt: str = "sphinx",
                            name: str = "the recording", context=None) -> dict:
    """Transcribe one recorded turn; user problems come back as ``ok: False`` with one sentence.

    Keys: ok, text (for the editable turn), raw, engine, seconds, audio (levels), confidence,
    context, unknown, unsure, message. Backend failures (a remote service down) raise
    AmbinavError like everywhere else.
    """
    try:
        audio = decode_audio(audio_bytes, name)
        tr = engine(stt, omap).transcribe(audio, context)
    except SpeechError as e:
        return {"ok": False, "text": "", "message": str(e), "engine": stt}
    out = tr.to_dict()
    doubt = unsure(tr, omap, context)
    out.update(ok=True, unknown=unknown_words(tr.text, omap), unsure=doubt,
               message=("I am not sure I heard that right: check the words, edit them, then send." if doubt
                        else "Check the words, edit them if needed, then send."))
    return out


def unsure(tr: Transcript, omap: ObjectMap | None, context=None) -> bool:
    """Whether a transcript should be checked with extra care before it is sent.

    True when the engine's confidence is below UNSURE_BELOW, the parser does not know a word,
    or, in a dialogue (``context``), the words would leave none of the current candidates (an
    answer misheard as another kind of object: "the green bottle" for "I mean a high chair").
    """
    if tr.confidence is not None and tr.confidence < UNSURE_BELOW:
        return True
    if unknown_words(tr.text, omap):
        return True
    before = getattr(context, "candidates", None)
    if omap is None or not before:
        return False
    from ambinav.dialogue.base import make_resolver

    after = make_resolver("map").resolve(tr.text, context).candidates
    return not set(after) & set(before)


def unknown_words(text: str, omap: ObjectMap | None) -> list[str]:
    """Words of ``text`` the map's parser has no meaning for (shown to the user before sending)."""
    from ambinav.language.vocab import Vocabulary

    if omap is None or not text:
        return []
    try:
        tokens = Vocabulary.from_map(omap).tokenize(text)
    except InputError:
        return []
    return [t.text for t in tokens if t.kind in ("unknown", "badid")]
