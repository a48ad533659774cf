"""A map's vocabulary and the tokenizer that reads a turn with it.

    voc = Vocabulary.from_map(omap)
    [t.kind for t in voc.tokenize("the red chair next to chair7")]
    # ['filler', 'color', 'cat', 'rel', 'id']

Tokens are found by longest match over n-grams, so "trash can", "on top of" and
"to the left of" are single tokens. Words no table knows come out as ``unknown``: they never
break a parse, they lower its confidence and are reported.
"""

from __future__ import annotations

import difflib
import re
import unicodedata
from dataclasses import dataclass, field

from ambinav.language import lexicon as lx
from ambinav.mapping.objectmap import ObjectMap

MAX_NGRAM = 6


@dataclass
class Token:
    kind: str  # id cat noun place color adj super rel pos ord num neg corr viewer pron one and comma from
    # poss (an owner: "the teacher's") filler unknown
    text: str
    value: object = None
    said: str | None = None  # the word as typed, when it was a slip read as ``text`` ("chiar")


def _norm_id(s: str) -> str:
    return re.sub(r"[\s_\-#]+", "", s.lower())


@dataclass
class Vocabulary:
    """Which said words mean which map categories, attribute values and ids."""

    categories: list[str] = field(default_factory=list)
    ids: dict[str, str] = field(default_factory=dict)  # normalised id -> id
    styles: dict[str, str] = field(default_factory=dict)  # said word -> attribute value
    desk_is_table: bool = True
    id_categories: dict[str, str] = field(default_factory=dict)  # id -> category, for "chair 5" = c5

    @classmethod
    def from_map(cls, omap: ObjectMap, desk_is_table: bool = True) -> Vocabulary:
        styles: dict[str, str] = {}
        for o in omap.objects:
            for k, v in o.attributes.items():
                for val in v if isinstance(v, list) else [v]:
                    if isinstance(val, str) and k not in ("color", "colour"):
                        _add_style(styles, val.lower())
                    elif val is True:
                        _add_style(styles, k.lower())
            if isinstance(o.extra.get("style"), str):
                _add_style(styles, o.extra["style"].lower())
        cats = sorted({o.category for o in omap.objects})
        # A category's modifier ("office" of "office chair") is a style word when said alone.
        for c in cats:
            words = c.split()
            for w in words[:-1]:
                styles.setdefault(w, w)
        return cls(cats, {_norm_id(o.id): o.id for o in omap.objects}, styles, desk_is_table,
                   {o.id: o.category for o in omap.objects})

    def category_for(self, noun: str) -> list[str]:
        """Map categories a said (singular) noun names: itself, categories ending in it, synonyms."""
        memo = self.__dict__.setdefault("_memo", {})
        if noun not in memo:
            memo[noun] = self._category_for(noun)
        return memo[noun]

    def _category_for(self, noun: str) -> list[str]:
        noun = noun.lower()
        if noun in self.categories:
            heads = [c for c in self.categories if c.endswith(" " + noun)]
            return [noun] + heads
        heads = [c for c in self.categories if c.endswith(" " + noun)]
        if heads:
            return heads
        # spaced or run together otherwise: "arm chair", "coffeetable", "fume-hood", "T.V."
        squash = noun.replace(" ", "")
        joined = [c for c in self.categories if c.replace(" ", "") == squash and len(squash) >= 2]
        if joined:
            return joined
        # a closed compound: "bench" for a workbench, "shelf" for a bookshelf
        heads = [c for c in self.categories if len(noun) >= 4 and c.endswith(noun) and " " not in c]
        if heads and noun in lx.KNOWN_NOUNS:
            return heads
        syn = dict(lx.SYNONYMS)
        if self.desk_is_table:
            syn.update(lx.DESK_TABLE)
        found = []
        for alt in syn.get(noun, ()):
            found += [c for c in self.categories if (c == alt or c.endswith(" " + alt)) and c not in found]
        return found

    def tokenize(self, text: str) -> list[Token]:
        text = _SIDE_OF_OWNER.sub(_side_of, text) if "s " in text else text
        said = normalize(text).split()
        owners = possessors(text)
        words = [w if w in owners else self.spelled(w) for w in said]  # "Smith's" is no slip for "sixth"
        out: list[Token] = []
        i = 0
        while i < len(words):
            tok, n = self._longest(words, i)
            if n > 1 and tok.kind == "rel" and words[i] in lx.FILLERS:
                # "is on the left side of": a phrase from the next word that reaches further wins
                nxt, m = self._longest(words, i + 1)
                if m > 1 and 1 + m > n and nxt.kind in ("rel", "pos"):
                    tok, n = self._longest(words[:i + 1], i)
            if words[i:i + n] != said[i:i + n]:
                tok = Token(tok.kind, tok.text, tok.value, said=" ".join(said[i:i + n]))
            if said[i] in owners and i + 1 < len(words) and (tok.kind == "unknown" or owners[said[i]]
                                                              and tok.kind in ("color", "adj", "style", "filler")):
                # "the teacher's desk", "Anna's laptop": whose it is, which the map cannot tell -
                # it names the desk as 'the' would
                tok = Token("poss", said[i])
            out.append(tok)
            i += n
        for k in range(len(out) - 2, -1, -1):
            if out[k].kind == "unknown" and out[k].text.endswith("s") and len(out[k].text) > 3 \
                    and out[k + 1].kind == "cat" and k > 0 and out[k - 1].text in ("the", "my", "our", "your"):
                out[k] = Token("poss", out[k].text)  # "the teachers desk": a transcript drops the apostrophe
        for k in range(len(out) - 1, 0, -1):
            if out[k].kind == "poss" and out[k - 1].kind == "unknown":
                out[k - 1] = Token("poss", out[k - 1].text)  # "John Smith's": the whole name owns it
        for k in range(len(out) - 1):
            if out[k].kind == "place" and out[k + 1].kind in ("cat", "noun"):
                out[k] = Token("filler", out[k].text)  # "the kitchen counter": which counter, not where
        return _modal_can(_merge_ids(out, self), words)

    def spelled(self, word: str) -> str:
        """The word meant by a slip ('chiar' -> 'chair', 'pls' -> 'please'); known words stay."""
        memo = self.__dict__.setdefault("_spelling_memo", {})
        if word not in memo:
            memo[word] = self._spelled(word)
        return memo[word]

    def _spelled(self, word: str) -> str:
        if word in lx.SPELLINGS:
            return lx.SPELLINGS[word]
        known = self.__dict__.get("_known")
        if known is None:
            known = lx.known_words() | {w for c in self.categories for w in c.split()} | set(self.styles)
            by_first: dict[str, list[str]] = {}
            for w in sorted(known):
                if len(w) >= 4:
                    by_first.setdefault(w[0], []).append(w)
            self.__dict__["_known"], self.__dict__["_by_first"] = known, by_first
        if len(word) < 4 or word in known or _norm_id(word) in self.ids or not word.isalpha() \
                or lx.singular(word) in known:
            return word
        # slips keep the first letter, or swap the first two ('hcair'); lengths differ by one at most
        by_first = self.__dict__["_by_first"]
        pool = [w for w in by_first.get(word[0], []) + by_first.get(word[1], [])
                if abs(len(w) - len(word)) <= 1 and (w[0] == word[0] or w[:2] == word[1::-1])]
        near = difflib.get_close_matches(word, pool, n=1, cutoff=0.8)
        return near[0] if near else word

    def _longest(self, words: list[str], i: int) -> tuple[Token, int]:
        # phrases recur across turns and across the robot's own checked descriptions: look each up once
        memo = self.__dict__.setdefault("_phrases", {})
        if len(memo) > 50_000:
            memo.clear()
        for n in range(min(MAX_NGRAM, len(words) - i), 0, -1):
            phrase = " ".join(words[i:i + n])
            if phrase not in memo:
                memo[phrase] = self._lookup(phrase, n)
            tok = memo[phrase]
            if tok is not None:
                return tok, n
        return Token("unknown", words[i]), 1

    def _lookup(self, p: str, n: int) -> Token | None:
        if p == ",":
            return Token("comma", p)
        if p in _POINTING:
            return Token("filler", p)  # "the chair over there": pointing, which the robot cannot see
        if _norm_id(p) in self.ids and (n == 1 or re.search(r"\d", p)):
            return Token("id", p, self.ids[_norm_id(p)])
        if p in lx.CORRECTIONS:
            return Token("corr", p, lx.CORRECTIONS[p])
        if p in lx.RELATIONS and n > 1:
            return Token("rel", p, lx.RELATIONS[p])
        if p in lx.POSITIONS and n > 1:
            return Token("pos", p, lx.POSITIONS[p])
        if p in lx.SUPERLATIVES:
            return Token("super", p, lx.SUPERLATIVES[p])
        for form, is_plural in ((p, False), (_singular_phrase(p), True)):
            cats = self.category_for(form)
            if cats:
                return Token("cat", p, (cats, form, is_plural and form != p))
        if n == 1 and p in lx.ROOM_PARTS:
            return Token("place", p, lx.ROOM_PARTS[p])  # "on the floor" (a "floor" lamp is read above)
        if p in self.styles:
            return Token("style", p, self.styles[p])
        if p in lx.COLORS:
            return Token("color", p, lx.COLORS[p])
        if n == 2 and p.split()[0] in lx.SHADE_WORDS and p.split()[1] in lx.COLORS:
            return Token("color", p, lx.COLORS[p.split()[1]])  # "light blue", "dark wood": a shade of one
        if p in lx.ADJECTIVES:
            return Token("adj", p, lx.ADJECTIVES[p])
        if p in lx.VIEWER_WORDS:
            return Token("viewer", p)
        if p in lx.PLACES:
            return Token("place", p)
        sp = _singular_phrase(p)
        if p in lx.KNOWN_NOUNS or sp in lx.KNOWN_NOUNS:
            return Token("noun", p, (sp if sp in lx.KNOWN_NOUNS else p, sp != p))
        if p in lx.ORDINALS:
            return Token("ord", p, lx.ORDINALS[p])
        if p in lx.NEGATIONS:
            return Token("neg", p)
        if p in lx.RELATIONS:
            return Token("rel", p, lx.RELATIONS[p])
        if p in lx.POSITIONS:
            return Token("pos", p, lx.POSITIONS[p])
        if n == 1:
            if p in ("one", "ones"):
                return Token("one", p, p == "ones")
            num = lx.number_word(p)
            if num is not None:
                return Token("ord" if num[1] == "ordinal" else "num", p, num[0])
            if p in ("it", "that", "this", "them", "those", "these", "there"):
                return Token("pron", p)
            if p in ("one", "ones"):
                return Token("one", p, p == "ones")
            if p in ("and", "plus", "also", "but"):
                return Token("and", p)
            if p in ("from", "of"):
                return Token("from", p)
            if p in ("left", "right", "front", "back", "middle", "end", "rear", "door", "entrance"):
                return Token("side", p)
            if p in ("something", "anything", "stuff"):
                return Token("any", p)
            if p in ("thing", "object", "item"):
                return Token("one", p, False)  # "the small thing on the desk": one of any kind
            if p in ("things", "objects", "items"):
                return Token("one", p, True)
            if p in lx.FILLERS or re.fullmatch(r"[a-z]", p):
                return Token("filler", p)
        elif p in lx.NUMBERS:
            return Token("num", p, lx.NUMBERS[p])
        return None


_POINTING = {"over there", "over here", "right there", "down there", "up there", "out there"}


_STYLE_ALIASES = {"round": ("circular", "oval", "rounded"), "wooden": ("wood",), "wood": ("wooden",),
                  "metal": ("metallic", "steel", "metal framed"), "leather": ("leathery",),
                  "plastic": ("plastic made",), "glass": ("glass topped",), "fabric": ("cloth", "upholstered")}


def _add_style(styles: dict[str, str], value: str) -> None:
    """A style value and the ways it is said: 'four-leg' as 'four leg', 'four legs', 'four legged'."""
    styles[value] = value
    for alias in _STYLE_ALIASES.get(value, ()):
        styles.setdefault(alias, value)  # "the circular table" where the map says round
    said = normalize(value)
    if not said or said == value and " " not in said:
        return
    styles.setdefault(said, value)
    head, _, last = said.rpartition(" ")
    if head and last.isalpha() and len(last) >= 3:
        num = lx.number_word(head)
        heads = [head] + ([str(num[0])] if num is not None and num[1] == "cardinal" else [])  # "4 legs"
        for h in heads:
            for form in ("", "s", "ed", last[-1] + "ed"):
                styles.setdefault(f"{h} {last}{form}", value)


# "on the table's left side", "at the sofa's right": a side of the thing, said as its own
_SIDE_OF_OWNER = re.compile(r"\b(on|to|at|by)\s+the\s+([a-z]+(?:\s[a-z]+)?)['\u2019]s\s+(left|right)"
                            r"(?:[\s-]?hand)?(?:\s+side)?\b", re.I)


def _side_of(m: re.Match) -> str:
    return f"{m.group(1)} the {m.group(3)} side of the {m.group(2)}"


_POSSESSIVE = re.compile(r"\b([a-z]+?)(?:['\u2019]s|s['\u2019])(?=\s+[a-z])", re.I)
_NOT_OWNERS = {"that", "it", "there", "here", "what", "who", "where", "let", "he", "she", "one", "everyone"}


def possessors(text: str) -> dict[str, bool]:
    """Words said as owners ('teacher' of "the teacher's desk", 'kids' of "the kids' table"), as
    ``normalize`` leaves them, each with whether it was a name (capitalised past the first word:
    "Mr Brown's desk" is no brown desk)."""
    out = {}
    for m in _POSSESSIVE.finditer(text):
        w = m.group(0).replace("\u2019", "'")
        word = w[:-2] if w.lower().endswith("'s") else w[:-1]
        if word.lower() not in _NOT_OWNERS:
            out[normalize(word)] = word[:1].isupper() and m.start() > 0
    return out


def _singular_phrase(p: str) -> str:
    head, _, last = p.rpartition(" ")
    s = lx.singular(last)
    return f"{head} {s}" if head else s


def _merge_ids(tokens: list[Token], voc: Vocabulary) -> list[Token]:
    """'chair 7' -> the id chair7 when the map has it; '#7', 'number 7' -> an id ending in 7."""
    out: list[Token] = []
    i = 0
    while i < len(tokens):
        t = tokens[i]
        nxt = tokens[i + 1] if i + 1 < len(tokens) else None
        m = re.fullmatch(r"#(\d+[a-z]?)", t.text) if out and out[-1].kind == "cat" else None
        kind_ids = [oid for oid in _suffix_ids(voc, m.group(1))
                    if voc.id_categories.get(oid) in out[-1].value[0]] if m else []
        if len(kind_ids) == 1:  # "the stool #4" for the stool labelled s4
            out[-1] = Token("id", f"{out[-1].text} {t.text}", kind_ids[0])
            i += 1
            continue
        if nxt is not None and nxt.kind in ("num", "unknown") and re.fullmatch(r"\d+[a-z]?", nxt.text):
            key = _norm_id(t.text + nxt.text)
            if key in voc.ids:
                out.append(Token("id", f"{t.text} {nxt.text}", voc.ids[key]))
                i += 2
                continue
            same_kind = [oid for oid in _suffix_ids(voc, nxt.text)
                         if t.kind == "cat" and voc.id_categories.get(oid) in t.value[0]]
            if len(same_kind) == 1:  # "chair 5" for the chair labelled c5
                out.append(Token("id", f"{t.text} {nxt.text}", same_kind[0]))
                i += 2
                continue
            numbered = t.text in ("number", "no", "num", "nr") and out and out[-1].kind == "cat"
            kind_ids = [oid for oid in _suffix_ids(voc, nxt.text)
                        if numbered and voc.id_categories.get(oid) in out[-1].value[0]]
            if len(kind_ids) == 1:  # "stool number 3" for the stool labelled stool3
                out[-1] = Token("id", f"{out[-1].text} {t.text} {nxt.text}", kind_ids[0])
                i += 2
                continue
            if t.kind in ("cat", "noun", "unknown") or t.text in ("number", "no", "id", "label", "labeled",
                                                                  "labelled", "tag", "tagged", "marked"):
                # An id-shaped word the map does not have: report it instead of guessing.
                said_label = t.text in ("number", "no", "id", "label", "labeled", "labelled", "tag", "tagged", "marked")
                out.append(Token("badid", f"{t.text}{nxt.text}", _suffix_ids(voc, nxt.text)
                                 if said_label or t.kind not in ("cat", "noun", "unknown") else []))
                i += 2
                continue
        if t.kind == "unknown" and t.text.startswith("#") and re.fullmatch(r"#\d+[a-z]?", t.text):
            out.append(Token("badid", t.text, _suffix_ids(voc, t.text[1:])))  # "#5": the one label ending so
            i += 1
            continue
        if t.kind == "unknown" and re.fullmatch(r"[a-z]+[_\-]?\d+[a-z]?", t.text):
            out.append(Token("badid", t.text, []))
            i += 1
            continue
        out.append(t)
        i += 1
    return out


def _modal_can(tokens: list[Token], words: list[str]) -> list[Token]:
    """'can you go to ...': the verb, not a (trash) can."""
    for k, t in enumerate(tokens[:-1]):
        if t.kind == "cat" and t.text == "can" and tokens[k + 1].text in ("you", "u", "i", "we", "someone", "one"):
            tokens[k] = Token("filler", t.text)
    return tokens


def _suffix_ids(voc: Vocabulary, digits: str) -> list[str]:
    return [oid for key, oid in voc.ids.items() if re.sub(r"^\D+", "", key) == digits]


_EMOJI = re.compile("[\U0001F000-\U0001FAFF\u2600-\u27BF\u2B00-\u2BFF\uFE0F\u200D]")


# "what's on the bench", "whatever is under the laptop": the thing there (said before a preposition)
_WHAT_IS = re.compile(r"\b(?:what|whatever|whats|whatevers)(?: is| s|s)?\s+(?=(?:on|under|underneath|beneath|in|inside|"
                      r"above|below|behind|next|beside|near|by|between|on top)\b)")


# "the one you're closest to", "the stool I am nearest": nearest to you / to me
_WHO_IS_NEAR = re.compile(r"\b(youre|you are|im|i am|were|we are)\s+((?:the\s+)?(?:closest|nearest|closer|nearer))"
                          r"(?:\s+to)?(?!\s+(?:to|the|a|an|that|this|it|its|those|these|me|you|us)\b)(?=\s*(?:,|$|\w))")
_SPEAKER = {"youre": "you", "you are": "you", "im": "me", "i am": "me", "were": "us", "we are": "us"}


# "in the top left corner", "the back right-hand corner": a corner, then which one as the viewer sees it
_CORNER = re.compile(r"\b(in|at|into|by|from|near) (?:the|a) (?:(far|back|top|upper|rear|near|front|bottom|lower"
                     r"|close) )?(left|right)(?: hand)? corner\b(?! of\b)")
_FAR_END = {"far": "at the back", "back": "at the back", "top": "at the back", "upper": "at the back",
            "rear": "at the back", "near": "at the front", "front": "at the front", "bottom": "at the front",
            "lower": "at the front", "close": "at the front"}


def _corner(m: re.Match) -> str:
    depth = f" {_FAR_END[m.group(2)]}" if m.group(2) else ""
    return f"in the corner{depth} on the {m.group(3)}"


# "the second one along (from the left)": counting along the row, no anchor
_ALONG = re.compile(r"\b(ones?)\s+along\b(?=\s*(?:$|,|from\b|please\b|then\b|to the\b|on the\b))")


# "the workbench on which the laptop sits", "the table under which the bin is": a relative clause
# fronted by its preposition names what is there
_ON_WHICH = re.compile(r"\b(on|upon|on top of|under|underneath|beneath|next to|beside|behind|near) which\s+"
                       r"((?:the|a|an|my|your)\s+(?:\w+\s+){0,2}?\w+)\s+(?:is|sits|stands|rests|lies|was|has been)"
                       r"(?:\s+(?:sitting|standing|resting|lying|placed|put|kept))?\b")
_WHICH_REL = {"on": "with", "upon": "with", "on top of": "with", "under": "above", "underneath": "above",
              "beneath": "above", "next to": "next to", "beside": "beside", "behind": "in front of", "near": "near"}


# "option 2", "choice number three", a bare "2." as the answer to a question: that one of the choices
_OPTION = re.compile(r"^\s*(?:(?:option|choice|answer)\s+(?:number\s+|no\s+)?)?(\d|two|three|four|five|six)"
                     r"(?:\s+(?:please|thanks|thank you))?\s*$|\b(?:option|choice)\s+(?:number\s+)?(\d|one|two|three|four|five|six)\b")


# moving along a row from the one just found: "the next one", "one further right", "the one before"
_ALONG_THE_ROW = [(re.compile(p), r) for p, r in (
    (r"\b(?:the\s+)?next\s+one(?:\s+(?:along|over|down|up))?\b(?!\s+(?:to|after|by)\b)", "the one to the right of it"),
    (r"\b(?:the\s+)?one\s+after\s+(?:that|it|this)(?:\s+one)?\b", "the one to the right of it"),
    (r"\b(?:the\s+)?(?:one\s+before\s+(?:that|it|this)(?:\s+one)?|one\s+before\s*$|previous\s+one)\b",
     "the one to the left of it"),
    (r"\b(?:the\s+)?one\s+(?:further|farther|more)\s+(?:to\s+the\s+|to\s+)?(right|left)\b", r"the one to the \1 of it"),
    (r"(?<!the )(?<!\w)one\s+to\s+the\s+(right|left)\s*$", r"the one to the \1 of it"),
    (r"\bto\s+its\s+(right|left)\s*$", r"to the \1 of it"),
)]


def _option(m: re.Match) -> str:
    said = m.group(1) or m.group(2)
    n = int(said) if said.isdigit() else lx.number_word(said)[0]
    return f"the {lx.ordinal_name(n)} one" if 1 <= n <= 9 else m.group(0)


# "I'm standing right next to you.": the speaker is where the viewer is, which the map already
# assumes; said as a sentence of its own it describes no object
_BY_YOU = re.compile(r"\b(?:im|i am|were|we are)\s+(?:standing\s+|sitting\s+|just\s+)?(?:right\s+)?"
                     r"(?:next to|beside|by|with|near|behind|at)\s+(?:you|the robot)\s*(?:[.!;]|$)")


def normalize(text: str) -> str:
    """Lower case, apostrophes dropped ("that's" -> "thats"), punctuation to spaces, commas kept.

    Hyphens join words apart ("left-hand" -> "left hand") except before digits ("chair-7").
    """
    t = unicodedata.normalize("NFKC", text).lower()
    t = _EMOJI.sub(" ", t)
    t = t.replace("\u2019", "'").replace("'s ", " ").replace("'", "")
    t = _BY_YOU.sub(" ", t)
    t = re.sub(r"\s+-+\s+|[\u2014\u2013]", " , ", t)  # a dash between words parts clauses as a comma does
    t = re.sub(r"-(?!\d)", " ", t)
    # "the right-hand table": the side names the table; "right-hand side of" stays a relation
    t = re.sub(r"\b(left|right) ?hand\b(?! ?side)", r"\1", t)
    t = _WHAT_IS.sub("the thing thats ", t)
    t = _CORNER.sub(_corner, t)
    t = _ALONG.sub(r"\1", t)
    t = _OPTION.sub(_option, t)
    # "the stool closet to the door": a slip for closest (a closet is 'the closet', 'a closet')
    t = re.sub(r"(?<!\bthe )(?<!\ba )(?<!\bthat )(?<!\bthis )(?<!\bmy )(?<!\byour )\bcloset to\b", "closest to", t)
    for pat, rep in _ALONG_THE_ROW:
        t = pat.sub(rep, t)
    t = re.sub(r"\bneither\s+(?!of\b)(.+?)\s+nor\s+", r"not \1 and not ", t)  # "neither black nor red"
    t = re.sub(r"\bthe latter\b", "the last one", t)
    t = re.sub(r"\bthe former\b", "the first one", t)
    t = _ON_WHICH.sub(lambda m: f"{_WHICH_REL[m.group(1)]} {m.group(2)}", t)
    t = _WHO_IS_NEAR.sub(lambda m: f"{m.group(2)} to {_SPEAKER[m.group(1)]}", t)
    t = re.sub(r"[,;:]", " , ", t)
    t = re.sub(r"[^\w\s,#\-]", " ", t)
    return re.sub(r"\s+", " ", t).strip()


def is_mostly_foreign(text: str) -> bool:
    """True when most letters are outside ASCII (another script) - we only read English."""
    letters = [c for c in text if c.isalpha()]
    return bool(letters) and sum(not c.isascii() for c in letters) > 0.5 * len(letters)
