"""A simulated user who knows the target and answers the robot's questions truthfully.

    user = SimulatedUser(omap, "chair4")
    res = session.turn("Please go to the chair.")
    while session.target is None:
        res = session.turn(user.answer(res))

It picks the offered choice that contains its target; when none does, or the robot offered
nothing, it describes the target itself with the same referring-expression generator the robot
uses (from the map it is given, which for a benchmark is the ground truth), and corrects the
robot when the target is not among the candidates.
"""

from __future__ import annotations

import numpy as np

from ambinav.dialogue.base import Resolution
from ambinav.errors import NotFoundError
from ambinav.geometry.camera import Pose2D
from ambinav.grounding.evaluate import Evaluator
from ambinav.grounding.index import MapIndex
from ambinav.grounding.refgen import describe
from ambinav.mapping.objectmap import ObjectMap


class SimulatedUser:
    """Answers from ground truth: ``omap`` holds the target ``target_id``."""

    def __init__(self, omap: ObjectMap, target_id: str, viewpoint: Pose2D | None = None):
        self.omap = omap
        self.target = target_id
        self.ix = MapIndex.build(omap, viewpoint if viewpoint is not None else omap.viewpoint())
        if target_id not in self.ix.pos:
            raise NotFoundError(f"the simulated user's target {target_id!r} is not in the map.")

    def answer(self, res: Resolution) -> str:
        """The next user turn after the robot's resolution ``res``."""
        t = self.target
        cands = [c for c in res.candidates if c in self.ix.pos]
        if cands == [t]:
            return "Yes, that one."
        for ch in res.choices:
            members = ch.get("ids") or [ch.get("id")]
            if t in members:
                label = ch["label"]
                return label[0].upper() + label[1:] + "."
        ev = Evaluator(self.ix)
        r = self.ix.pos[t]
        if t in cands:
            S = np.array([self.ix.pos[c] for c in cands], int)
            return _cap(describe(ev, r, S)) + "."
        cat = self.ix.cat[r]
        S = self.ix.where([cat])
        S = S[~np.isin(S, [self.ix.pos[c] for c in cands])]
        text = describe(ev, r, S)
        if text == t:
            return f"No, I mean {t}."
        if text.startswith("the one") or text.startswith("the "):
            text = text.replace(" one", f" {cat}", 1) if " one" in text else text
        return f"No, not that one, {text}." if cands else f"I mean {text}."


def _cap(s: str) -> str:
    return s[0].upper() + s[1:] if s else s
