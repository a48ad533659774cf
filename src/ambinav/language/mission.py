"""Mission parsing: the paper's four components of the first turn (time, position, object, action).

    >>> m = parse_mission("At 3 pm, take the cup on the table to the kitchen")
    >>> m.action, m.category, m.position, m.destination, m.time_text
    ('take', 'cup', 'on the table', 'kitchen', 'at 3 pm')

Times go through dateparser ("in ten minutes", "tomorrow morning", "at 3 pm"); the object's
category through the synonym table ("seat" -> chair, "bin" -> trash can). Where a carried thing
goes ("to workbench2", "over to the teacher's desk", "put it on the shelf") is the destination,
cut from the text that describes the object (``find_destination``).
"""

from __future__ import annotations

import datetime as dt
import re
from functools import lru_cache

from ambinav.dialogue.base import MissionSpec
from ambinav.language import lexicon as lx
from ambinav.language.refexp import parse
from ambinav.language.vocab import Vocabulary, normalize

# Most specific first: a purpose clause ("go to the shade to close them") wins over "go to".
ACTIONS: list[tuple[str, str]] = [
    ("turn_on", r"\b(turn|switch|power)\s+on\b|\b(turn|switch|power)\s+(the\s+|it\s+|that\s+)?\w+(\s+\w+)?\s+on\b"),
    ("turn_off", r"\b(turn|switch|power)\s+(off|out)\b|\b(turn|switch|power)\s+(the\s+|it\s+|that\s+)?\w+(\s+\w+)?\s+off\b"),
    ("go_to", r"\b(take|bring|lead|walk|guide)\s+(me|us)\s+(over\s+)?to\b"),
    ("bring", r"\b(bring|fetch|grab|deliver)\b|(?<!left )(?<!right )\bhand\b(?!\s+side)|\bget\s+(me|us|him|her|them)\b|\bget\s+(the|a|an|my|our|some|that|this|those|these)\s+(?!way\b)|\bgive\s+(me|us)\b|\bpass\s+me\b"),
    ("take", r"\b(take|carry|move|put|place|throw|toss|dump|chuck|drop)\b(?!\s+(a\s+)?(look|picture|photo|seat)\b)"
             r"(?=.*\b(to|into|onto|in|on)\b)"),
    # "move the stool behind the bench", "put the cup next to the laptop": where it goes, not 'to'
    ("take", r"\b(put|place|move|set)\b(?=.*\b(next\s+to|beside|behind|under|underneath|by|near|against|"
             r"in\s+front\s+of|on\s+top\s+of)\b)"),
    ("clean", r"\b(clean|wipe|tidy|dust|mop|vacuum|sweep|wash)\w*\b"),
    ("close", r"\b(close|shut|draw|closing|shutting)\b"),
    ("open", r"\bopen(ing)?\b"),
    # "would you mind checking the fridge": the -ing form after a polite opener
    ("check", r"\b(check(ing)?|inspect(ing)?|examin(e|ing)|look(ing)?\s+at|ha(ve|ving)\s+a\s+look|"
              r"tak(e|ing)\s+a\s+look|verify(ing)?|monitor)\b"),
    ("find", r"\b(find|locate|search|look\s+for|where\s+is|where\s+s|show\s+me|point\s+to|spot)\b"),
    ("go_to", r"\b(go|navigate|drive|head|move|come|walk|visit|approach|reach|get)\b"),
]
_TIME_CUE = re.compile(
    # strong cues only: "by the window" or "in front of" must not wake the date parser
    r"\b(tomorrow|today|tonight|noon|midnight|morning|afternoon|"
    r"evening|am|pm|a\.m|p\.m|o'?clock|minutes?|mins?|hours?|hrs?|seconds?|monday|tuesday|wednesday|"
    r"thursday|friday|saturday|sunday|later|\d{1,2}:\d{2})\b"
    r"|\d{1,2}:\d{2}|\d\s*(am|pm)\b|\b(half|quarter)\s+(past|to)\b", re.I)
_PERIODS = {"morning": 9, "afternoon": 15, "evening": 19, "tonight": 20, "night": 21, "noon": 12,
            "midday": 12, "lunchtime": 12}


@lru_cache(maxsize=1)
def default_vocabulary() -> Vocabulary:
    """A vocabulary of everyday indoor nouns, for parsing a mission without a map."""
    # a said synonym ("couch", "bin", "screen") maps to its canonical category, so drop it here
    canonical = {w for w in lx.KNOWN_NOUNS if not any(a in lx.KNOWN_NOUNS for a in lx.SYNONYMS.get(w, ()))}
    return Vocabulary(categories=sorted(canonical | {"chair", "sofa", "table", "cup", "tv", "monitor",
                                                     "trash can", "blind", "lamp"}))


def parse_mission(text: str, voc: Vocabulary | None = None, now: dt.datetime | None = None) -> MissionSpec:
    """The mission in a first turn. ``voc`` maps nouns to a map's categories; ``now`` anchors times."""
    return split_mission(text, voc, now)[0]


def split_mission(text: str, voc: Vocabulary | None = None,
                  now: dt.datetime | None = None) -> tuple[MissionSpec, str]:
    """The mission, and the rest of the text that describes the object (time and destination removed)."""
    voc = voc or default_vocabulary()
    raw = text if isinstance(text, str) else str(text)
    spec = MissionSpec()
    rest = raw
    when, span = find_time(raw, now)
    if when is not None:
        spec.time, spec.time_text = when.isoformat(timespec="minutes"), span.lower()
        rest = re.sub(re.escape(span), " ", rest, count=1, flags=re.I)
    low = normalize(rest)
    for name, pattern in ACTIONS:
        if re.search(pattern, low):
            spec.action = name
            break
    if spec.action in ("take", "bring"):
        found = find_destination(rest, voc, spec.action)
        if found is not None:
            spec.destination, rest = found
        elif spec.action == "bring":
            spec.destination = "me"
    # "go to the shade to close them": the purpose clause names the action, not the object
    rest = re.sub(r"\bto\s+(close|open|clean|wipe|check|turn\s+\w+|switch\s+\w+|shut)\b.*$", " ", rest,
                  flags=re.I)
    rest = _action_clause(rest, voc)
    q = parse(rest, voc)
    np_ = q.np
    if np_.categories:
        spec.category = np_.noun if np_.noun in np_.categories else np_.categories[0]
    elif np_.missing:
        spec.category = np_.missing
    elif np_.ids:
        spec.category = None
    if np_.count:
        spec.quantity = int(np_.count)
    spec.position = _position(rest, np_.noun or np_.missing)
    return spec, rest


# Where a carried object goes: "to the kitchen", "over to workbench2", "into the bin"; after a
# putting verb also "on the shelf", "next to the door" ("put the cup on the table")
_TO = re.compile(r"\b(?:(?:over|back|across|up|down|along|round|around)\s+)?(?:to|into|onto|in\s+to|on\s+to)\b", re.I)
_PUT_VERB = re.compile(r"\b(put|place|set|leave|drop|stand|lay|hang|move|throw|toss|dump|chuck)\b", re.I)
_PUT_AT = re.compile(r"\b(?:(?:over|back|down|up)\s+)?(?:on\s+top\s+of|next\s+to|on|onto|in|into|inside|beside|by|under|"
                     r"underneath|behind|in\s+front\s+of|near)\b", re.I)
_DEST_DET = re.compile(r"^\s*(?:the|my|our|your|his|her|their|a|an)\s+", re.I)
# what follows the place said: "to the kitchen please", "to tab2 for me", "to the sink and come back"
_DEST_END = re.compile(r"\s*(?:[,;]|\b(?:and|then|please|pls|for\s+me|for\s+us|right\s+now|now|thanks|thank\s+you|"
                       r"soon|asap|quickly|straight\s+away|when\s+you\s+can)\b)", re.I)
_BEFORE_TO = {"next", "close", "closer", "closest", "near", "nearer", "nearest", "adjacent", "due", "facing", "up",
              "turned", "according"}
_PERSON = {"me", "us", "him", "her", "them"}


def find_destination(text: str, voc: Vocabulary, action: str = "take") -> tuple[str, str] | None:
    """``(destination as said, the text without it)`` for a carrying request, or None.

    "Take the cup on the table to the kitchen" -> ('kitchen', 'Take the cup on the table');
    "Take the laptop to workbench2" -> ('workbench2', ...); "Put the mug on the shelf" -> ('shelf', ...).
    A 'to' that belongs to a relation ("the cup closest to the door", "to the left of") is not one,
    nor one with nothing named before it.
    """
    cuts = [(m, False) for m in reversed(list(_TO.finditer(text)))]
    if action == "take" and _PUT_VERB.search(text):
        # "put the cup on the table", "move the stool next to the desk": the first place word
        # after the object says where it goes
        cuts += [(m, True) for m in _PUT_AT.finditer(text)]
    for m, put in cuts:
        before, after = text[:m.start()], text[m.end():]
        words = normalize(before).split()
        if not words or words[-1] in _BEFORE_TO or " ".join(words[-2:]) in ("to the", "in the"):
            continue
        if put and words[-1] in ("is", "are", "that", "thats", "which", "sits", "stands", "lies"):
            continue  # "put the cup that is on the desk in the sink": where it is now, not where it goes
        dest = _DEST_END.split(_DEST_DET.sub("", after), maxsplit=1)[0]
        dest = re.sub(r"[\s.!?,;:]+$", "", dest).strip()
        if not dest or not re.search(r"[a-z0-9]", dest, re.I):
            continue
        head = voc.tokenize(after)
        first = next((t for t in head if t.kind != "filler"), None)
        if first is not None and first.kind in ("rel", "pos", "side", "super"):
            continue  # "to the left of the door", "to the right": a relation, not a place
        if not parse(before, voc).np.has_head:
            continue  # "take me to the chair" is read as going, not as carrying 'me'
        low = dest.lower()
        named = low in lx.PLACES or low in _PERSON or parse(after, voc).np.has_head
        if not named and not put:
            continue
        return dest, before + " "
    return None


_TIME_WORDS = set(
    "at in on by this next tomorrow today tonight noon midnight midday morning afternoon evening night "
    "lunchtime am pm a.m a.m. p.m p.m. oclock o'clock minute minutes min mins hour hours hr hrs second "
    "seconds day days week weeks monday tuesday wednesday thursday friday saturday sunday half an a "
    "quarter past to and later from now couple few".split())
_TIME_EDGE = {"at", "in", "on", "by", "and", "to", "a", "an", "this", "next", "from", "past"}


def unread_time(text: str) -> str | None:
    """A time said with numbers that ``find_time`` could not read ("at 25 pm"), for the reply."""
    for span in time_spans(text):
        if re.search(r"\d", span):
            return span
    return None


def time_spans(text: str) -> list[str]:
    """Runs of time words that hold a strong cue, as said ("at 3 pm", "in ten minutes")."""
    spans, run = [], []
    for m in re.finditer(r"\S+", text + " ."):
        word = m.group().lower().rstrip(".,;:!?")
        timeish = word in _TIME_WORDS or re.fullmatch(r"\d{1,2}([:.]\d{2})?(am|pm)?", word) is not None \
            or lx.number_word(word) is not None and lx.number_word(word)[1] == "cardinal"
        if timeish:
            run.append(m)
        if not timeish or m.group()[-1] in ".,;:!?":
            while run and run[-1].group().lower().rstrip(".,;:!?") in _TIME_EDGE:
                run.pop()
            while len(run) > 1 and run[0].group().lower() in _TIME_EDGE - {"at", "in", "on", "by", "this", "next"}:
                run.pop(0)
            # "chair 5 at 3 pm": a bare number before a preposition is a label, not a date
            while len(run) > 1 and _is_number(run[0].group()) and run[1].group().lower() in ("at", "in", "on", "by"):
                run.pop(0)
            span = text[run[0].start():run[-1].end()].rstrip(".,;:!?") if run else ""
            if span and _TIME_CUE.search(span):
                spans.append(span)
            run = []
    return spans


def _is_number(word: str) -> bool:
    w = word.lower().rstrip(".,;:!?")
    return w.isdigit() or (lx.number_word(w) or (0, ""))[1] == "cardinal"


def find_time(text: str, now: dt.datetime | None = None) -> tuple[dt.datetime | None, str]:
    """The first time expression and when it is, or (None, '') for "now"."""
    if not isinstance(text, str) or not _TIME_CUE.search(text):
        return None, ""
    import dateparser

    now = now or dt.datetime.now().replace(second=0, microsecond=0)
    settings = {"RELATIVE_BASE": now, "PREFER_DATES_FROM": "future", "RETURN_AS_TIMEZONE_AWARE": False}
    found = []
    spans = time_spans(text)
    # dateparser reads only the time words: parsing a span is a few times cheaper than searching a sentence
    for span in spans:
        try:
            when = dateparser.parse(_spelled_out(span), languages=["en"], settings=settings)
        except (ValueError, OverflowError):  # "in 99999999999 hours"
            when = None
        if when is None:  # "on monday tuesday at 5 pm": the longest tail dateparser reads
            for tail in _tails(span):
                try:
                    when = dateparser.parse(_spelled_out(tail), languages=["en"], settings=settings)
                except (ValueError, OverflowError):
                    when = None
                if when is not None:
                    span = tail
                    break
        if when is not None:
            found.append((span, when))
    if not spans:  # a cue in words the span finder does not know: let dateparser search the sentence
        from dateparser.search import search_dates

        try:
            found = search_dates(_spelled_out(text), languages=["en"], settings=settings) or []
        except (ValueError, OverflowError):
            found = []
    for span, when in found:
        words = span.lower().split()
        # dateparser reads "to", "on", "second", "may" as dates; keep only spans with a real cue
        if re.search(r"[a-z]\d|\d[a-z]{1,2}\b(?<!am)(?<!pm)", span.lower()) and not re.search(r"\d\s*(am|pm)\b", span.lower()):
            continue  # "at T13" names an object, not a time
        if not _TIME_CUE.search(span) or words in (["on"], ["to"], ["at"], ["in"], ["this"], ["next"]):
            continue
        if re.fullmatch(r"(in|at|on|by)\s+(the\s+)?\w+", span.lower()) and not re.search(
                r"\d|noon|midnight|morning|afternoon|evening|tonight|tomorrow|today|monday|tuesday|"
                r"wednesday|thursday|friday|saturday|sunday", span.lower()):
            continue
        when = _next_on_the_clock(when, span, now)
        m = re.search(r"\b(morning|afternoon|evening|tonight|night|noon|midday|lunchtime)\b", span.lower())
        if m and not re.search(r"\d", span):
            when = when.replace(hour=_PERIODS[m.group(1)], minute=0)
        if re.fullmatch(r"(tomorrow|today)\s+at\s+(\d{1,2})", span.lower().strip()):
            h = int(span.split()[-1])
            if h > 23:
                continue  # "tomorrow at 99" is no time
            when = when.replace(hour=h if h >= 7 or h == 0 else h + 12, minute=0)
        return when, span
    return None, ""


def _tails(span: str, most: int = 2) -> list[str]:
    """Shorter spans from the later time words on ('tuesday at 5 pm', 'at 5 pm'), longest first."""
    words = span.split()
    starts = [k for k in range(1, len(words)) if words[k].lower() in ("at", "in", "on", "by", "tomorrow", "today")
              or words[k - 1].lower() in ("monday", "tuesday", "wednesday", "thursday", "friday", "saturday",
                                          "sunday", "noon", "tomorrow", "today")]
    return [" ".join(words[k:]) for k in starts[:most]]


def _spelled_out(text: str) -> str:
    """Phrases dateparser does not read, in words it does ("half an hour" -> "30 minutes")."""
    t = re.sub(r"\bhalf an hour\b", "30 minutes", text, flags=re.I)
    t = re.sub(r"\ba quarter of an hour\b", "15 minutes", t, flags=re.I)
    return _PAST_TO.sub(_clock, t)


_PAST_TO = re.compile(r"\b(?:a\s+)?(half|quarter)\s+(past|to)\s+(\w+)\b", re.I)


def _clock(m: re.Match) -> str:
    """'half past three' -> '3:30', 'quarter to five' -> '4:45' (dateparser reads neither)."""
    w = m.group(3).lower()
    h = int(w) if w.isdigit() else (lx.number_word(w) or (0, ""))[0] if (lx.number_word(w) or (0, ""))[1] == "cardinal" \
        else None
    if h is None or not 1 <= h <= 12:
        return m.group(0)
    mins = 30 if m.group(1).lower() == "half" else 15
    if m.group(2).lower() == "to":
        h, mins = (h - 1) or 12, 60 - mins
    return f"{h}:{mins:02d}"


def _next_on_the_clock(when: dt.datetime, span: str, now: dt.datetime) -> dt.datetime:
    """A clock time said without am/pm ('at 7:30', 'half past three'): the next time the clock
    shows it, in the morning or the afternoon."""
    if re.search(r"\b(am|pm|a\.m|p\.m|morning|afternoon|evening|tonight|night|noon|midnight|tomorrow|today|"
                 r"monday|tuesday|wednesday|thursday|friday|saturday|sunday)\b|\d(am|pm)\b", span.lower()) \
            or not re.search(r"\d{1,2}:\d{2}|\b(half|quarter)\s+(past|to)\b", span.lower()) or when.hour > 12:
        return when
    h12 = when.hour % 12
    options = [now.replace(hour=h12 + k, minute=when.minute, second=0, microsecond=0) + dt.timedelta(days=d)
               for d in (0, 1) for k in (0, 12)]
    return min(t for t in options if t > now)


def _action_clause(text: str, voc: Vocabulary) -> str:
    """'I'd like a cup of tea, take me to the kettle': the object is the one the request names.

    When the first clause that asks for something comes after others that do not, and it names
    an object, the text from it on describes the target; the clauses before give the reason.
    """
    parts = re.split(r"\s*(?:[,;:\u2014\u2013]|\s-+\s|\.\.+)\s*", text)  # a dash or '...' parts clauses too
    if len(parts) < 2:
        return text
    for k, part in enumerate(parts):
        if any(re.search(p, normalize(part)) for _, p in ACTIONS):
            if k == 0:
                return text
            tail = ", ".join(parts[k:])
            np_ = parse(tail, voc).np
            return tail if (np_.categories or np_.ids or np_.missing) else text
    return text


def _position(text: str, noun: str | None) -> str | None:
    """The positional phrase after the object's noun, as said ('on the table')."""
    if not noun:
        return None
    low = normalize(text).replace(" , ", " ")
    words = low.split()
    last = noun.split()[-1]
    for i, w in enumerate(words):
        if w == last or lx.singular(w) == last:
            tail = " ".join(words[i + 1:]).strip()
            tail = re.sub(r"^(please|that|which|who)\s+(is\s+)?", "", tail)
            return tail or None
    return None
