"""Versioned prompt files (``prompts/<name>-v<N>.txt``) and the texts built from them.

    setup_text("multi", n_images=8)        # the set-up instruction (the paper's Fig. 7, our wording)
    mission_messages("Go to the chair.", ["chair", "table"])

Changing a prompt means adding ``<name>-v<N+1>.txt``; the version used is recorded in every
turn's usage (``prompt``), so reports say which wording produced them.
"""

from __future__ import annotations

import datetime as dt
import re
from functools import cache
from pathlib import Path
from string import Template

from ambinav.errors import NotFoundError

PROMPT_DIR = Path(__file__).with_name("prompts")

LAYOUTS = {
    "multi": "You receive $n images, taken one after another while the robot turned on the spot, "
             "each turned $step degrees further to the left (counter-clockwise) than the one before. "
             "They are numbered in the order given: the first image, the second image, and so on.",
    "sequential": "The $n images arrive one per message before the person's first turn; they were "
                  "taken one after another while the robot turned on the spot, each $step degrees "
                  "further to the left. They are numbered in the order they arrived. Until the "
                  "person speaks, answer each image with OK.",
    "grid": "You receive one picture made of $n panels in a grid of $rows rows and $cols columns, "
            "numbered in reading order (left to right, then top to bottom); each panel shows its "
            "number in its top-left corner. The panels were taken one after another while the robot "
            "turned on the spot, each $step degrees further to the left. \"The <which> image\" means "
            "the panel with that number.",
    "strip": "You receive one picture made of $n panels side by side, numbered from left to right; "
             "each panel shows its number in its top-left corner. The panels were taken one after "
             "another while the robot turned on the spot, each $step degrees further to the left. "
             "\"The <which> image\" means the panel with that number.",
    "focused": "You receive cut-outs of the robot's views that show only the objects still in "
               "question; only those objects are marked. The cut-outs are numbered in the order "
               "given: the first image, the second image, and so on.",
}

MISSION_SCHEMA = {
    "name": "mission",
    "strict": True,
    "schema": {
        "type": "object",
        "additionalProperties": False,
        "required": ["action", "category", "time", "time_text", "position", "destination", "quantity"],
        "properties": {
            "action": {"type": "string", "enum": ["go_to", "find", "bring", "take", "wait"]},
            "category": {"type": ["string", "null"]},
            "time": {"type": ["string", "null"]},
            "time_text": {"type": ["string", "null"]},
            "position": {"type": ["string", "null"]},
            "destination": {"type": ["string", "null"]},
            "quantity": {"type": "integer"},
        },
    },
}


@cache
def load_prompt(name: str, version: int | None = None) -> tuple[str, str]:
    """(text, "name-vN") of a prompt file; the highest version when ``version`` is None."""
    files = {int(m.group(1)): p for p in PROMPT_DIR.glob(f"{name}-v*.txt")
             if (m := re.fullmatch(rf"{re.escape(name)}-v(\d+)\.txt", p.name))}
    if not files:
        raise NotFoundError(f"no prompt file named {name}-v*.txt in {PROMPT_DIR}.")
    v = max(files) if version is None else version
    if v not in files:
        raise NotFoundError(f"no prompt {name}-v{v}.txt; versions: {sorted(files)}.")
    return files[v].read_text(encoding="utf-8").strip(), f"{name}-v{v}"


def setup_text(strategy: str, n_images: int, rows: int = 1, cols: int = 1, step_deg: float = 45.0,
               version: int | None = None) -> tuple[str, str]:
    """The set-up (system) instruction for a strategy, and its version tag."""
    text, tag = load_prompt("setup", version)
    layout = Template(LAYOUTS[strategy]).substitute(n=n_images, rows=rows, cols=cols,
                                                    step=f"{step_deg:g}")
    return Template(text).substitute(layout=layout), tag


def mission_messages(text: str, categories: list[str], now: dt.datetime | None = None,
                     version: int | None = None) -> tuple[list[dict], str]:
    """Messages for the LLM's D1 mission parse (JSON answer), and the prompt's version tag."""
    instr, tag = load_prompt("mission", version)
    now = now or dt.datetime.now()
    system = Template(instr).substitute(now=now.strftime("%Y-%m-%dT%H:%M (%A)"),
                                        categories=", ".join(categories) or "unknown")
    return [{"role": "system", "content": system}, {"role": "user", "content": text}], tag


ORDINALS = ["first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth", "ninth",
            "tenth", "eleventh", "twelfth", "thirteenth", "fourteenth", "fifteenth", "sixteenth"]


def ordinal(i: int) -> str:
    """1 -> "first"; past the word list, "17th"."""
    if 1 <= i <= len(ORDINALS):
        return ORDINALS[i - 1]
    suffix = "th" if 10 <= i % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(i % 10, "th")
    return f"{i}{suffix}"


def answer_sentences(picks: list[tuple[str, str, int]]) -> str:
    """The paper's response format for (category, id, 1-based image) picks."""
    return " ".join(f"The {cat} is labeled as {oid} in the {ordinal(img)} image." for cat, oid, img in picks)
