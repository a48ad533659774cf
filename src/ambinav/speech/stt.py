"""Speech to text: one Protocol, backends registered by name (``--stt``).

    stt = make_stt("sphinx", omap=ObjectMap.load("objects.json"))
    stt.transcribe(load_audio("command.wav")).text        # 'go to the chair next to c8'

- ``sphinx`` (default, offline): PocketSphinx with a domain language model and dictionary built at
  run time from the object map (rebuilt when the map's words change), see ``sphinx.py``.
- ``sphinx-general``: PocketSphinx with its general English model (the baseline).
- ``openai:whisper-1`` or any model string of the VLM backends (``vllm:...``, ``http(s)://BASE#MODEL``):
  an OpenAI-compatible ``/v1/audio/transcriptions`` endpoint, same keys and base URLs as the VLM.
- ``faster-whisper:PATH``: a CTranslate2 Whisper model directory the user has (optional extra).
"""

from __future__ import annotations

import re
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Protocol

from ambinav.errors import AmbinavError, InputError
from ambinav.mapping.objectmap import ObjectMap
from ambinav.speech.audio import Audio, SpeechError, check_speech
from ambinav.speech.vocab import number_to_words


@dataclass
class Transcript:
    text: str  # for the parser: lowercase words, spoken ids joined back ("c eight" -> "c8")
    raw: str  # what the engine said
    engine: str
    seconds: float = 0.0  # decoding time
    audio: dict = field(default_factory=dict)  # level statistics of check_speech
    confidence: float | None = None  # the engine's posterior of the words, when it has one
    context: bool = False  # decoded with the model of the robot's last question

    def to_dict(self) -> dict:
        return {"text": self.text, "raw": self.raw, "engine": self.engine,
                "seconds": round(self.seconds, 3), "audio": self.audio,
                "confidence": self.confidence, "context": self.context}


class SpeechToText(Protocol):
    name: str

    def transcribe(self, audio: Audio, context=None) -> Transcript:
        """``context``: the dialogue's DialogueContext (what the robot just asked), or None."""

    def set_map(self, omap: ObjectMap | None) -> None: ...


STT_BACKENDS: dict[str, Callable[..., SpeechToText]] = {}


def register_stt(name: str):
    """Class or factory decorator: ``factory(arg: str | None, omap=...)`` builds the backend."""
    def deco(factory):
        STT_BACKENDS[name] = factory
        return factory
    return deco


def make_stt(spec: str = "sphinx", omap: ObjectMap | None = None) -> SpeechToText:
    """A backend by name: ``sphinx``, ``sphinx-general``, ``faster-whisper:PATH`` or a model string."""
    import ambinav.speech.sphinx  # noqa: F401  (registers sphinx, sphinx-general)

    spec = (spec or "").strip()
    name, _, arg = spec.partition(":")
    if name in STT_BACKENDS:
        return STT_BACKENDS[name](arg or None, omap=omap)
    if spec.startswith(("http://", "https://")) or ":" in spec:
        return RemoteSTT(spec, omap=omap)
    raise InputError(f"unknown speech-to-text backend {spec!r}; choose sphinx, sphinx-general, "
                     "faster-whisper:PATH, openai:whisper-1 or http(s)://BASE#MODEL.")


def clean_text(raw: str, omap: ObjectMap | None) -> str:
    """An engine's words as the parser reads them: lowercase, no fillers or punctuation, ids joined."""
    text = re.sub(r"<[^>]+>|\[[^\]]+\]|\(\d+\)", " ", raw.lower())
    text = re.sub(r"[^\w\s'#-]", " ", text)
    return join_ids(re.sub(r"\s+", " ", text).strip(), omap)


def join_ids(text: str, omap: ObjectMap | None) -> str:
    """Spoken ids back to map ids: "c eight" or "c 8" -> "c8", "chair twelve" -> "chair12" when the map has it."""
    if not omap or not text:
        return text
    words = {w for c in omap.categories for w in c.split()}
    for obj in sorted(omap.objects, key=lambda o: -len(o.id)):
        parts = re.findall(r"[a-z]+|\d+", obj.id.lower())
        if len(parts) < 2 or not any(p.isdigit() for p in parts):
            continue
        # "table one" stays words ("the table, one with a laptop"); "table 1" and "c eight" are ids
        spell = not any(p in words for p in parts)
        alts = [(f"(?:{p}|{re.escape(number_to_words(int(p)))})" if spell else p) if p.isdigit()
                else re.escape(p) for p in parts]
        text = re.sub(r"\b" + r"\s*".join(alts) + r"\b", obj.id, text)
    return text


def expected_answers(context, max_ids: int = 12) -> tuple[list[str], list[str]]:
    """(choice labels, candidate ids) the robot's last question offered; empty when it asked nothing.

    ``context`` is an ambinav.dialogue.base.DialogueContext (or None). A real robot knows its own
    question, so the recogniser may expect its answers.
    """
    res = context.resolutions[-1] if context is not None and getattr(context, "resolutions", None) else None
    if res is None or not res.question:
        return [], []
    labels = [str(c["label"]) for c in res.choices if c.get("label")]
    ids = list(res.candidates) if len(res.candidates) <= max_ids else []
    return labels, ids


def _nothing(engine: str) -> SpeechError:
    return SpeechError(f"I did not catch that: {engine} recognised no words.")


def whisper_prompt(omap: ObjectMap | None, context=None) -> str | None:
    """Whisper's prompt: the map's categories, and the robot's last question when it asked one."""
    parts = []
    if omap and omap.objects:
        parts.append("Commands to a robot about the " + ", ".join(omap.categories) + ".")
    res = context.resolutions[-1] if context is not None and getattr(context, "resolutions", None) else None
    if res is not None and res.question:
        parts.append(res.question)
    return " ".join(parts) or None


class RemoteSTT:
    """An OpenAI-compatible ``/v1/audio/transcriptions`` endpoint (model strings as for the VLM)."""

    name = "remote"

    def __init__(self, spec: str, omap: ObjectMap | None = None, timeout: float = 30.0):
        from ambinav.vlm.models import parse_model

        self.endpoint = parse_model(spec)
        self.name = f"{self.endpoint.provider}:{self.endpoint.model}"
        self.omap, self.timeout = omap, timeout

    def set_map(self, omap: ObjectMap | None) -> None:
        self.omap = omap

    def transcribe(self, audio: Audio, context=None) -> Transcript:
        import openai

        stats = check_speech(audio)
        kwargs = {"api_key": self.endpoint.api_key, "timeout": self.timeout, "max_retries": 1}
        if self.endpoint.base_url:
            kwargs["base_url"] = self.endpoint.base_url
        client = openai.OpenAI(**kwargs)
        request = {"model": self.endpoint.model, "file": ("speech.wav", audio.wav_bytes(), "audio/wav"),
                   "language": "en"}
        prompt = whisper_prompt(self.omap, context)
        if prompt:  # Whisper's prompt nudges it towards the map's words and the question's answers
            request["prompt"] = prompt
        t0 = time.perf_counter()
        try:
            out = client.audio.transcriptions.create(**request)
        except openai.APIStatusError as e:
            raise AmbinavError(f"the transcription service {self.endpoint.label} answered HTTP "
                               f"{e.status_code}.") from None
        except openai.APIError as e:
            raise AmbinavError(f"the transcription service {self.endpoint.label} failed "
                               f"({e.__class__.__name__}).") from None
        raw = (getattr(out, "text", None) or "").strip() if not isinstance(out, str) else out.strip()
        text = clean_text(raw, self.omap)
        if not text:
            raise _nothing(self.name)
        return Transcript(text, raw, self.name, time.perf_counter() - t0, stats)


@register_stt("faster-whisper")
class FasterWhisperSTT:
    """A local Whisper model directory through faster-whisper (``pip install faster-whisper``)."""

    name = "faster-whisper"

    def __init__(self, path: str | None = None, omap: ObjectMap | None = None):
        if not path or not Path(path).is_dir():
            raise InputError(f"faster-whisper needs a model directory (faster-whisper:PATH), got {path!r}.")
        try:
            from faster_whisper import WhisperModel
        except ImportError:
            raise AmbinavError("faster-whisper is not installed; pip install faster-whisper to use it.") from None
        self.model = WhisperModel(path, device="cpu", compute_type="int8")
        self.omap = omap

    def set_map(self, omap: ObjectMap | None) -> None:
        self.omap = omap

    def transcribe(self, audio: Audio, context=None) -> Transcript:
        stats = check_speech(audio)
        t0 = time.perf_counter()
        prompt = whisper_prompt(self.omap, context)
        segments, _ = self.model.transcribe(audio.samples, language="en", initial_prompt=prompt)
        raw = " ".join(s.text for s in segments).strip()
        text = clean_text(raw, self.omap)
        if not text:
            raise _nothing(self.name)
        return Transcript(text, raw, self.name, time.perf_counter() - t0, stats)
