"""Word error rate between what was meant and what was heard, after spoken-form normalisation.

    word_errors("Go to C 8, the grey one", "go to c eight the gray one")   # (0, 7)

Both sides become lowercase spoken words: punctuation and apostrophes go, digits and ids are
spelled out ("c8" -> "c eight"), and spelling variants count as one word ("grey"/"gray").
"""

from __future__ import annotations

import re

import numpy as np

from ambinav.speech.vocab import number_to_words

SAME = {"grey": "gray", "okay": "ok", "centre": "center", "colour": "color", "towards": "toward",
        "alright": "all right", "whiteboards": "white boards", "whiteboard": "white board",
        "thats": "that is", "its": "it is", "im": "i am", "hmm": "hm"}


def spoken_words(text: str) -> list[str]:
    t = text.lower().replace("\u2019", "'").replace("'", "")
    t = re.sub(r"(?<=[a-z])(?=\d)|(?<=\d)(?=[a-z])", " ", t)  # c8 -> c 8, 3pm -> 3 pm
    t = re.sub(r"\d+", lambda m: f" {number_to_words(int(m.group()))} ", t)
    t = re.sub(r"[^a-z\s]", " ", t)
    words = []
    for w in t.split():
        words += SAME.get(w, w).split()
    return words


def word_errors(ref: str, hyp: str) -> tuple[int, int]:
    """(substitutions + deletions + insertions, reference length) by Levenshtein over words."""
    r, h = spoken_words(ref), spoken_words(hyp)
    row = np.arange(len(h) + 1)
    hw = np.array(h, dtype=object)
    for i, w in enumerate(r, 1):
        sub = row[:-1] + (hw != w)
        new = np.empty_like(row)
        new[0] = i
        best = np.minimum(sub, row[1:] + 1)
        for j in range(1, len(h) + 1):  # insertions chain along the row
            new[j] = min(best[j - 1], new[j - 1] + 1)
        row = new
    return int(row[-1]), len(r)
