"""Reading a VLM's answer: the paper's sentences or JSON, checked against the map and the images.

    parse_answer("The chair is labeled as chair7 in the fourth image.", shown=[...], known={...})
    -> Answer(ids=["chair7"], picks=[("chair", "chair7", 4)])

Accepted forms: one or more sentences "The <object> is labeled as <ID> in the <which> image."
(<which>: first..sixteenth, 1st, 4th, 4, last); or JSON -- ``{"objects": [{"object", "id",
"image"}]}``, a bare list of such entries, ``{"id", "image"}``, or ``{"candidates": [ids]}`` --
also inside a fenced block. Every problem raises AnswerError whose message is written to be
sent back to the model (the resolver re-asks once with it).
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field

from ambinav.errors import AmbinavError
from ambinav.vlm.prompts import ORDINALS, ordinal


class AnswerError(AmbinavError):
    """An answer that cannot be used; the message says why, addressed to the model."""


@dataclass
class Answer:
    ids: list[str]  # distinct ids in the order given
    picks: list[tuple[str, str, int]] = field(default_factory=list)  # (object, id, 1-based image)


_SENTENCE = re.compile(
    r"the\s+(?P<obj>[^.\n]{1,60}?)\s+(?:is|are)\s+label(?:l)?ed\s+(?:as\s+)?(?P<id>[^\n]{1,80}?)\s+"
    r"in\s+the\s+(?P<which>[\w-]+(?:\s+[\w-]+)?)\s+(?:image|picture|panel|photo|view)",
    re.IGNORECASE)
_REFUSAL = re.compile(r"\b(i'?m sorry|i cannot|i can'?t|i am unable|i'?m unable|unable to (help|assist)|"
                      r"as an ai)\b", re.IGNORECASE)
_SEVERAL = re.compile(r"\s*(?:,|/|;|\bor\b|\band\b|&)\s*", re.IGNORECASE)


def parse_answer(text: str | None, shown: list[set[str]], known: set[str], *,
                 allowed: set[str] | None = None, expect_one: bool = False,
                 refusal: str | None = None, truncated: bool = False,
                 categories: dict[str, str] | None = None) -> Answer:
    """Parse and check an answer.

    ``shown[i]`` holds the ids marked in image i+1 as sent; ``known`` every id of the map;
    ``allowed`` the ids the model may choose among (None: any shown id); ``categories`` id ->
    category, to fill in the object word of JSON answers that omit it.
    """
    if refusal:
        raise AnswerError(f"you declined to answer ({_short(refusal)}); the task is only to read the "
                          "ID tags drawn on the images.")
    text = (text or "").strip()
    if not text:
        raise AnswerError("your answer was empty.")
    if truncated:
        raise AnswerError("your answer was cut off before it ended; answer briefly.")
    picks = _json_picks(text, categories or {})
    if picks is None:
        picks = _sentence_picks(text)
    if not picks:
        if _REFUSAL.search(text):
            raise AnswerError("you declined to answer; the task is only to read the ID tags drawn on "
                              "the images and name the objects that fit.")
        raise AnswerError("no sentence of the form \"The <object> is labeled as <ID> in the <which> "
                          "image.\" was found in your answer.")
    return _check(picks, shown, known, allowed, expect_one)


def _check(picks, shown, known, allowed, expect_one) -> Answer:
    n = len(shown)
    marked = {oid for ids in shown for oid in ids}
    canon = {k.lower(): k for k in known}
    out: list[tuple[str, str, int]] = []
    for obj, raw_id, img in picks:
        oid = canon.get(raw_id.lower())
        img = n if img == -1 else img  # "the last image"
        if oid is None:
            raise AnswerError(f"there is no object {raw_id!r}; use only IDs written on the tags.")
        if img is not None and not 1 <= img <= n:
            raise AnswerError(f"there is no {ordinal(img)} image; there {'is' if n == 1 else 'are'} "
                              f"{n} image{'s' if n != 1 else ''}.")
        if oid not in marked:
            raise AnswerError(f"{oid} is not marked in any of the images.")
        if img is None:
            img = next(i + 1 for i, ids in enumerate(shown) if oid in ids)
        elif oid not in shown[img - 1]:
            where = [ordinal(i + 1) for i, ids in enumerate(shown) if oid in ids]
            raise AnswerError(f"{oid} is not marked in the {ordinal(img)} image (it is in the "
                              f"{', '.join(where)}).")
        if allowed is not None and oid not in allowed:
            raise AnswerError(f"{oid} is not one of the objects still in question "
                              f"({', '.join(sorted(allowed))}).")
        out.append((obj, oid, img))
    ids = list(dict.fromkeys(oid for _, oid, _ in out))
    if expect_one and len(ids) > 1:
        raise AnswerError(f"you named {len(ids)} objects ({', '.join(ids)}) where exactly one was asked.")
    return Answer(ids, out)


def _sentence_picks(text: str) -> list[tuple[str, str, int | None]]:
    picks = []
    for m in _SENTENCE.finditer(text):
        raw = m.group("id").strip().strip("\"'`*[]()<>").strip()
        parts = [p.strip().strip("\"'`*[]()<>") for p in _SEVERAL.split(raw) if p.strip()]
        if len(parts) > 1:
            raise AnswerError(f"one sentence named several IDs ({raw!r}); write one sentence per ID.")
        if not parts or not re.fullmatch(r"[\w.:-]+", parts[0]):
            raise AnswerError(f"{raw!r} is not an ID; copy the ID from the tag.")
        picks.append((m.group("obj").strip().lower(), parts[0], _which(m.group("which"))))
    return picks


def _which(word: str) -> int:
    w = word.strip().lower().removeprefix("image").strip()
    if w in ORDINALS:
        return ORDINALS.index(w) + 1
    m = re.fullmatch(r"(?:no\.?\s*|#)?(\d+)(?:st|nd|rd|th)?", w)
    if m:
        return int(m.group(1))
    if w in ("last", "final"):
        return -1  # replaced by the real count in _check via the range test
    raise AnswerError(f"{word!r} does not say which image; write first, second, third, ...")


def _json_picks(text: str, categories: dict[str, str]) -> list[tuple[str, str, int | None]] | None:
    """Picks from a JSON answer; None when the text holds no JSON at all."""
    body = text
    fence = re.search(r"```(?:json)?\s*(.*?)(?:```|$)", text, re.DOTALL)
    if fence:
        body = fence.group(1)
    start = min((i for i in (body.find("{"), body.find("[")) if i >= 0), default=-1)
    if start < 0 or (not fence and start > 0 and _SENTENCE.search(text)):
        return None
    try:
        data = json.loads(body[start:].strip())
    except json.JSONDecodeError:
        try:
            data, _ = json.JSONDecoder().raw_decode(body[start:].strip())
        except json.JSONDecodeError:
            raise AnswerError("your JSON answer is invalid or cut off.") from None
    if isinstance(data, dict):
        if "objects" in data:
            data = data["objects"]
        elif "candidates" in data:
            data = data["candidates"]
        else:
            data = [data]
    if not isinstance(data, list):
        raise AnswerError("your JSON answer should be a list of objects with \"id\" and \"image\".")
    picks = []
    for entry in data:
        if isinstance(entry, str):
            entry = {"id": entry}
        if not isinstance(entry, dict) or not isinstance(entry.get("id"), str | int):
            if isinstance(entry, dict) and isinstance(entry.get("id"), list):
                raise AnswerError("one JSON entry named several IDs; give one entry per ID.")
            raise AnswerError("each JSON entry needs an \"id\" string.")
        raw = str(entry["id"]).strip()
        if len([p for p in _SEVERAL.split(raw) if p]) > 1:
            raise AnswerError(f"one JSON entry named several IDs ({raw!r}); give one entry per ID.")
        img = entry.get("image")
        if img is not None:
            img = _which(str(img)) if not isinstance(img, int) or isinstance(img, bool) else img
        obj = str(entry.get("object") or categories.get(raw, "object")).lower()
        picks.append((obj, raw, img))
    return picks


def _short(text: str) -> str:
    return " ".join(text.split())[:120]
