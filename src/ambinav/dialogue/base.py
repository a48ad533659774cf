"""Records and the Resolver protocol shared by the map resolver, the VLM resolvers and the dialogue loop.

A resolver turns one user turn, read in the context of the earlier turns and the current
candidate set, into a Resolution: the candidate ids that remain, a reply in the paper's
format, and a clarifying question while more than one candidate remains.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol

from ambinav.errors import InputError
from ambinav.geometry.camera import Pose2D
from ambinav.language.lexicon import natural_sorted
from ambinav.mapping.objectmap import ObjectMap


@dataclass
class MissionSpec:
    """The four components of the first turn: when, where, what, and what to do."""

    action: str = "go_to"
    category: str | None = None
    time: str | None = None  # ISO 8601 in local time, None = now
    time_text: str | None = None
    position: str | None = None  # the positional phrase as said
    destination: str | None = None  # "to the kitchen" for take/bring
    quantity: int = 1

    def to_dict(self) -> dict:
        return dict(self.__dict__)


@dataclass
class Resolution:
    """What one turn left: candidate ids (in natural order: chair2 before chair10), reply text,
    optional question and choices."""

    candidates: list[str]
    reply: str
    question: str | None = None
    choices: list[dict] = field(default_factory=list)  # [{"id", "label"}] for the question's buttons
    mission: MissionSpec | None = None
    not_understood: list[str] = field(default_factory=list)
    confidence: float = 1.0
    failed: bool = False  # the turn could not be processed (model error, ...): candidates unchanged
    error: str | None = None
    usage: dict = field(default_factory=dict)  # tokens, requests, timings

    def __post_init__(self):
        self.candidates = natural_sorted(self.candidates)  # the order people read, whichever resolver

    @property
    def target(self) -> str | None:
        return self.candidates[0] if len(self.candidates) == 1 else None

    def to_dict(self) -> dict:
        d = {"candidates": list(self.candidates), "reply": self.reply}
        if self.question:
            d["question"] = self.question
        if self.choices:
            d["choices"] = self.choices
        if self.mission is not None:
            d["mission"] = self.mission.to_dict()
        if self.not_understood:
            d["not_understood"] = self.not_understood
        if self.failed:
            d["failed"] = True
            d["error"] = self.error
        if self.usage:
            d["usage"] = self.usage
        return d


@dataclass
class DialogueContext:
    """What a resolver sees of the dialogue so far."""

    omap: ObjectMap
    viewpoint: Pose2D | None
    turns: list[str] = field(default_factory=list)  # earlier turns, oldest first
    resolutions: list[Resolution] = field(default_factory=list)
    mission: MissionSpec | None = None

    @property
    def candidates(self) -> list[str] | None:
        """The current candidate set, None before the first turn."""
        return self.resolutions[-1].candidates if self.resolutions else None


class Resolver(Protocol):
    name: str

    def resolve(self, text: str, ctx: DialogueContext) -> Resolution:
        """Resolve one turn. Must not raise on any text: bad input becomes a reply saying what was wrong."""


RESOLVERS: dict[str, Callable[..., Resolver]] = {}


def register_resolver(name: str):
    def deco(factory):
        RESOLVERS[name] = factory
        return factory
    return deco


def make_resolver(spec: str, **kwargs) -> Resolver:
    """``map``, ``vlm``, ``hybrid`` (the latter two take a model string in kwargs or after a colon)."""
    import ambinav.dialogue.backends  # noqa: F401  (registers the built-in resolvers)

    name, _, arg = spec.partition(":")
    if name not in RESOLVERS:
        raise InputError(f"unknown resolver {spec!r}; choose one of: {', '.join(sorted(RESOLVERS))}.")
    return RESOLVERS[name](arg, **kwargs) if arg else RESOLVERS[name](**kwargs)
