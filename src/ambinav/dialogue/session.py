"""A dialogue across turns: the candidates after each turn, the robot's question, the mission.

    s = DialogueSession(ObjectMap.load("objects.json"))
    s.turn("Please go to the chair.").question   # 'Do you mean the one by the window, ...?'
    s.turn("The high one.").candidates           # ['chair4']
    s.target, s.transcript()

Each turn narrows the current candidates (type B) or adds a constraint (type A); the
resolver keeps the previous set when a turn would leave nothing and says so.
"""

from __future__ import annotations

import datetime as dt

from ambinav.dialogue.base import DialogueContext, MissionSpec, Resolution, Resolver, make_resolver
from ambinav.errors import InputError
from ambinav.geometry.camera import Pose2D
from ambinav.language.lexicon import count
from ambinav.mapping.objectmap import ObjectMap


class DialogueSession:
    """State across turns over one map; ``max_turns`` = the paper's k (None = no limit)."""

    def __init__(self, omap: ObjectMap, resolver: str | Resolver = "map", viewpoint: Pose2D | None = None,
                 max_turns: int | None = None):
        if max_turns is not None and max_turns < 1:
            raise InputError(f"max_turns must be at least 1, got {max_turns}.")
        self.omap = omap
        self.resolver = make_resolver(resolver) if isinstance(resolver, str) else resolver
        self.viewpoint = viewpoint if viewpoint is not None else omap.viewpoint()
        self.max_turns = max_turns
        self.ctx = DialogueContext(omap, self.viewpoint)
        self.started = dt.datetime.now().isoformat(timespec="seconds")

    @property
    def candidates(self) -> list[str]:
        return list(self.ctx.candidates or [])

    @property
    def target(self) -> str | None:
        c = self.ctx.candidates
        return c[0] if c is not None and len(c) == 1 else None

    @property
    def mission(self) -> MissionSpec | None:
        return self.ctx.mission

    @property
    def done(self) -> bool:
        return self.max_turns is not None and len(self.ctx.turns) >= self.max_turns

    def turn(self, text: str) -> Resolution:
        """Resolve one user turn in the context of the earlier ones."""
        if self.done:
            used = "the one turn" if self.max_turns == 1 else f"all {self.max_turns} turns"
            return Resolution(self.candidates, f"We have used {used}; please start a new request.", failed=True,
                              error=f"more than {count(self.max_turns, 'turn')}")
        res = self.resolver.resolve(text, self.ctx)
        self.ctx.turns.append(text if isinstance(text, str) else str(text))
        self.ctx.resolutions.append(res)
        if res.mission is not None and self.ctx.mission is None:
            self.ctx.mission = res.mission
        if self.target is not None and self.mission is not None:
            res.reply += " " + mission_sentence(self.mission, self.target)
        return res

    def transcript(self) -> dict:
        """Everything said, JSON-ready: turns with their resolutions, the mission and the target."""
        return {
            "started": self.started,
            "resolver": getattr(self.resolver, "name", type(self.resolver).__name__),
            "viewpoint": None if self.viewpoint is None else self.viewpoint.as_list(),
            "turns": [{"text": t, **r.to_dict()} for t, r in zip(self.ctx.turns, self.ctx.resolutions, strict=True)],
            "mission": None if self.mission is None else {**self.mission.to_dict(), "target": self.target},
            "target": self.target,
        }


_VERBS = {"go_to": "go to", "find": "find", "bring": "bring", "take": "take", "clean": "clean",
          "close": "close", "open": "open", "turn_on": "turn on", "turn_off": "turn off", "check": "check"}


def mission_sentence(m: MissionSpec, target: str) -> str:
    """'Mission: take cup3 to the kitchen at 2026-12-12T15:00.'"""
    verb = _VERBS.get(m.action, m.action.replace("_", " "))
    dest = ""
    if m.destination:
        # a label ("workbench2", "table 3") is said without 'the'
        dest = " to you" if m.destination in ("me", "us") else f" to {m.destination}" \
            if any(ch.isdigit() for ch in m.destination) else f" to the {m.destination}"
    when = f" at {m.time.replace('T', ' ')}" if m.time else " now"
    qty = f" ({m.quantity} wanted)" if m.quantity > 1 else ""
    return f"Mission: {verb} {target}{dest}{when}{qty}."
