"""Pronunciations for the domain vocabulary: CMUdict entries, compounds, and a letter-to-sound guess.

Words the dictionary lacks ("whiteboard", "leftmost", "chair7") get a pronunciation from their
parts (the longest split into dictionary words, digits spoken as numbers), else from simple
English letter-to-sound rules, so the domain model can contain every word of the map.
"""

from __future__ import annotations

import functools
import re
from pathlib import Path

from ambinav.speech.vocab import number_to_words


def model_dir() -> Path:
    from pocketsphinx import get_model_path

    return Path(get_model_path()) / "en-us"


@functools.lru_cache(maxsize=1)
def cmudict_variants() -> dict[str, list[str]]:
    """Every CMUdict pronunciation of a word, the main one first ("the": DH AH, DH IY, DH IH)."""
    table: dict[str, list[str]] = {}
    with open(model_dir() / "cmudict-en-us.dict", encoding="utf-8") as f:
        for line in f:
            word, _, phones = line.strip().partition(" ")
            table.setdefault(word.split("(")[0], []).append(phones.strip())
    return table


@functools.lru_cache(maxsize=1)
def cmudict() -> dict[str, str]:
    return {w: v[0] for w, v in cmudict_variants().items()}


# Fillers said other ways than CMUdict's one reading: "hmm" as a hum. (A bare long "M" and
# "um"/"uh" as ER M/ER were tried too: more insertions, dev WER up.)
FILLER_VARIANTS = {"hmm": ["HH AH M"], "hm": ["HH AH M"]}


def variants(word: str) -> list[str]:
    """The pronunciations of ``word``: CMUdict's main one, the fillers', and non-rhotic readings.

    CMUdict's other variants ("the" DH IY, "to" T IH, "a" EY) are left out: with them the
    development set's word error rate rose from 11.3 % to 13.6 % (more short words to confuse).
    """
    word = word.lower()
    base = [pronounce(word)] + FILLER_VARIANTS.get(word, [])
    out: list[str] = []
    for ph in base:
        for v in (ph, non_rhotic(ph)):
            if v not in out:
                out.append(v)
    return out


# Digraphs first, then single letters; vowels get their most common short reading.
_LTS = [("tion", "SH AH N"), ("sion", "ZH AH N"), ("ough", "AO"), ("igh", "AY"), ("sch", "S K"),
        ("tch", "CH"), ("ch", "CH"), ("sh", "SH"), ("th", "TH"), ("ph", "F"), ("wh", "W"),
        ("ck", "K"), ("ng", "NG"), ("qu", "K W"), ("ee", "IY"), ("ea", "IY"), ("oo", "UW"),
        ("ou", "AW"), ("ow", "OW"), ("oi", "OY"), ("oy", "OY"), ("ai", "EY"), ("ay", "EY"),
        ("au", "AO"), ("aw", "AO"), ("ie", "IY"), ("ei", "EY"), ("er", "ER"), ("ar", "AA R"),
        ("or", "AO R"), ("ir", "ER"), ("ur", "ER"),
        ("a", "AE"), ("b", "B"), ("c", "K"), ("d", "D"), ("e", "EH"), ("f", "F"), ("g", "G"),
        ("h", "HH"), ("i", "IH"), ("j", "JH"), ("k", "K"), ("l", "L"), ("m", "M"), ("n", "N"),
        ("o", "AA"), ("p", "P"), ("q", "K"), ("r", "R"), ("s", "S"), ("t", "T"), ("u", "AH"),
        ("v", "V"), ("w", "W"), ("x", "K S"), ("y", "IY"), ("z", "Z")]


def letter_to_sound(word: str) -> str:
    w = re.sub(r"[^a-z]", "", word.lower())
    if len(w) > 2 and w.endswith("e") and w[-2] not in "aeiou":
        w = w[:-1]  # silent final e
    phones, i = [], 0
    while i < len(w):
        for graph, ph in _LTS:
            if w.startswith(graph, i):
                if not phones or phones[-1] != ph:
                    phones.append(ph)
                i += len(graph)
                break
        else:
            i += 1
    return " ".join(phones) or "AH"


@functools.lru_cache(maxsize=4096)
def pronounce(word: str) -> str:
    word = word.lower()
    d = cmudict()
    if word in d:
        return d[word]
    parts = re.findall(r"[a-z']+|\d+", word)
    if len(parts) > 1 or (parts and parts[0].isdigit()):
        return " ".join(pronounce(p) if not p.isdigit() else
                        " ".join(pronounce(x) for x in number_to_words(int(p)).split()) for p in parts)
    for cut in range(len(word) - 2, 1, -1):  # the longest dictionary prefix with a known rest
        head, tail = word[:cut], word[cut:]
        if head in d and (tail in d or len(tail) >= 3):
            return f"{d[head]} {pronounce(tail)}"
    return letter_to_sound(word)


_VOWELS = {"AA", "AE", "AH", "AO", "AW", "AY", "EH", "ER", "EY", "IH", "IY", "OW", "OY", "UH", "UW"}


def non_rhotic(phones: str) -> str:
    """The r-dropping reading of British and many other speakers: "chair" CH EH R -> CH EH AH.

    An R after a vowel and not before one goes ("door" D AO, "corner" K AO N AH); a final ER
    becomes AH. Returns the input when nothing changes.
    """
    p = phones.split()
    out = []
    for i, ph in enumerate(p):
        if ph == "R" and i > 0 and p[i - 1] in _VOWELS and (i + 1 == len(p) or p[i + 1] not in _VOWELS):
            if p[i - 1] == "EH":
                out.append("AH")  # the centring glide of "air"
            continue
        out.append("AH" if ph == "ER" and i == len(p) - 1 else ph)
    return " ".join(out)


def write_dictionary(words: list[str], path: str | Path) -> Path:
    """A PocketSphinx dictionary of just these words with their variants (``variants``).

    A small dictionary loads in milliseconds (the full CMUdict takes seconds) and keeps the
    search to the domain's words.
    """
    path = Path(path)
    lines = []
    for w in sorted(set(words) - {"<s>", "</s>"}):
        for k, ph in enumerate(variants(w)):
            lines.append(f"{w} {ph}" if k == 0 else f"{w}({k + 1}) {ph}")
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path
