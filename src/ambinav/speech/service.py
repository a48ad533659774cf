"""One call for the places that take speech (console /api/speech, chat --voice, transcribe).

    out = transcribe_for_dialogue(Path("turn.wav").read_bytes(), omap)
    out["ok"], out["text"]        # True, 'the one by the door'
    # or {"ok": False, "message": "I did not catch that: the recording is silent.", ...}

The transcript is never sent to the dialogue from here: callers show it (editable) and the user
sends it, so a garbled transcript cannot choose an object unseen. ``unknown`` lists the words the
map's parser would not understand, for the caller to highlight.
"""

from __future__ import annotations

import os
import threading

from ambinav.errors import InputError
from ambinav.mapping.objectmap import ObjectMap
from ambinav.speech.audio import SpeechError, decode_audio
from ambinav.speech.stt import SpeechToText, make_stt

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
                            name: str = "the recording") -> dict:
    """Transcribe one recorded turn; user problems come back as ``ok: False`` with one sentence.

    Keys: ok, text (for the editable turn), raw, engine, seconds, audio (levels), unknown, message.
    Backend failures (a remote service down) raise AmbinavError like everywhere else.
    """
    try:
        audio = decode_audio(audio_bytes, name)
        tr = engine(stt, omap).transcribe(audio)
    except SpeechError as e:
        return {"ok": False, "text": "", "message": str(e), "engine": stt}
    out = tr.to_dict()
    out.update(ok=True, unknown=unknown_words(tr.text, omap),
               message="Check the words, edit them if needed, then send.")
    return out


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
