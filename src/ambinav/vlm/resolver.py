"""The ``vlm`` and ``hybrid`` resolvers: marked views to a vision-language model, turn by turn.

    r = make_resolver("vlm:ollama:qwen2.5vl:7b", strategy="focused", sweeps="out/render")
    r = make_resolver("hybrid:openai:gpt-4o", sweeps=[sweep])     # map narrows, VLM decides

Each turn: on the first turn the LLM parses the mission (JSON schema, structured outputs where
the server has them); then one Chat Completions request carries the set-up instruction, the
dialogue so far and the images of the chosen strategy. Chat Completions keeps no state, so
every request re-sends the set-up instruction, all earlier turns with the answers (rebuilt from
the candidate sets) and the images: ``multi``/``grid``/``strip``/``sequential`` carry the
first turn's images in the history, so every request re-sends all ω views; ``focused`` sends
only the current crops in the current turn and drops earlier images from the history (their
turns stay as text), so each crop travels in one request only.

An answer naming an unknown id, an image that does not show it, an object outside the allowed
set, several ids where one was asked, or no parsable sentence is sent back once with the
error stated; a second bad answer, a timeout, HTTP errors after retries or the turn's deadline
end the turn with ``Resolution(failed=True, error=...)`` and unchanged candidates, and the
dialogue goes on. Usage (requests, images, image and text tokens, server-reported tokens,
seconds, prompt version) is in every ``Resolution.usage``.

Hybrid: the map resolver narrows first. When it leaves one candidate (or fails) its result
stands and no VLM request is made. Otherwise the VLM chooses among the map's candidates only
(only they are marked under ``focused``); an answer outside them is a disagreement, re-asked
once with the allowed ids stated; if the VLM still disagrees or fails, the map's candidates
stand and the reply says so.
"""

from __future__ import annotations

import json
import math
import os
import re
import time
from pathlib import Path

from ambinav.dialogue.base import (
    DialogueContext,
    MissionSpec,
    Resolution,
    make_resolver,
    register_resolver,
)
from ambinav.errors import AmbinavError, InputError, NotFoundError
from ambinav.language.lexicon import natural_sorted
from ambinav.mapping.objectmap import ObjectMap
from ambinav.mapping.sweep import Sweep, load_sweep, map_image_sweeps
from ambinav.vlm.client import ChatClient
from ambinav.vlm.images import image_part
from ambinav.vlm.models import parse_model
from ambinav.vlm.parse import Answer, AnswerError, parse_answer
from ambinav.vlm.prompts import MISSION_SCHEMA, answer_sentences, mission_messages, setup_text
from ambinav.vlm.tokens import add_usage, request_tokens, tokenizer_name
from ambinav.vlm.views import STRATEGIES, Shown, show

MODEL_ENV = "AMBINAV_VLM_MODEL"  # defaults for callers that only pass a resolver name
STRATEGY_ENV = "AMBINAV_VLM_STRATEGY"
DETAIL_ENV = "AMBINAV_VLM_DETAIL"
SWEEPS_ENV = "AMBINAV_VLM_SWEEPS"  # sweep directories (or folders of them), os.pathsep-separated


class VLMResolver:
    """Resolve turns by asking a VLM about the marked views (see the module docstring)."""

    name = "vlm"

    def __init__(self, model: str | None = None, *, strategy: str | None = None, detail: str | None = None,
                 sweeps=None, client=None, timeout: float = 60.0, retries: int = 3,
                 turn_deadline: float = 180.0, max_tokens: int = 300, image_format: str = "jpeg",
                 llm_mission: bool = True, backoff: float = 1.0, **_unused):
        strategy = strategy or os.environ.get(STRATEGY_ENV) or "multi"
        detail = detail or os.environ.get(DETAIL_ENV) or "high"
        if strategy not in STRATEGIES:
            raise InputError(f"unknown image strategy {strategy!r}; choose one of {', '.join(STRATEGIES)}.")
        if detail not in ("low", "high", "auto"):
            raise InputError(f"unknown image detail {detail!r}; choose low, high or auto.")
        self.strategy, self.detail = strategy, detail
        self.turn_deadline, self.max_tokens = float(turn_deadline), int(max_tokens)
        self.image_format, self.llm_mission = image_format, llm_mission
        if client is None:
            model = model or os.environ.get(MODEL_ENV)
            if not model:
                raise InputError(f"the {self.name} resolver needs a model string, e.g. --resolver "
                                 f"{self.name}:openai:gpt-4o, or {MODEL_ENV} in the environment.")
            client = ChatClient(parse_model(model), timeout=timeout, retries=retries, backoff=backoff)
        self.client = client
        # a wrong --sweeps (or AMBINAV_VLM_SWEEPS) path fails here, not as a failed answer every turn
        _check_sweeps(sweeps if sweeps is not None else _env_sweeps())
        self._sweep_arg = sweeps
        self._sweeps: dict[str, Sweep] | None = None
        self._parts: dict[tuple, dict] = {}  # encoded image parts, reused across the turns of a run
        self.last_shown: Shown | None = None

    # ---- the Resolver protocol ------------------------------------------------------------
    def resolve(self, text: str, ctx: DialogueContext) -> Resolution:
        return self.resolve_among(text, ctx)

    def resolve_among(self, text: str, ctx: DialogueContext, allowed: list[str] | None = None,
                      mission: MissionSpec | None = None) -> Resolution:
        """One turn; ``allowed`` restricts the answer (hybrid), ``mission`` skips the LLM parse."""
        t0 = time.monotonic()
        deadline = t0 + self.turn_deadline
        usage: dict = {"requests": 0, "images": 0, "image_tokens": 0, "text_tokens": 0,
                       "strategy": self.strategy, "tokenizer": tokenizer_name()}
        mission = mission or ctx.mission or _first_mission(ctx)
        pool = None
        try:
            sweep = self._sweep(ctx)  # before any request: without views there is nothing to ask
            if mission is None:
                mission = self._parse_mission(text, ctx, deadline, usage)
            pool = allowed or _pool(ctx, mission)
            shown = show(self.strategy, ctx.omap, sweep,
                         candidates=pool if self.strategy == "focused" else None, detail=self.detail)
            self.last_shown = shown
            if not any(shown.marked):
                raise InputError(f"no object in question is marked in the views of snapshot point {sweep.id}.")
            expect_one = _picks_a_choice(text, ctx)
            answer = self._ask(text, ctx, sweep, shown, allowed, expect_one, deadline, usage)
        except AmbinavError as e:  # VLMError, AnswerError, InputError, NotFoundError
            usage["seconds"] = round(time.monotonic() - t0, 3)
            keep = ctx.candidates if ctx.candidates is not None else (pool or [])
            return Resolution(sorted(keep), reply=f"Sorry, I could not work that out: {e}",
                              mission=mission, failed=True, error=str(e), usage=usage)
        usage["seconds"] = round(time.monotonic() - t0, 3)
        return _resolution(ctx.omap, answer, mission, usage)

    # ---- requests -------------------------------------------------------------------------
    def _ask(self, text, ctx, sweep, shown, allowed, expect_one, deadline, usage) -> Answer:
        messages = self._messages(text, ctx, sweep, shown, allowed, expect_one, deadline, usage)
        categories = {o.id: o.category for o in ctx.omap.objects}
        known = set(categories)
        for attempt in (1, 2):
            reply = self._send(messages, usage, deadline)
            try:
                return parse_answer(reply.text, shown.marked, known,
                                    allowed=None if allowed is None else set(allowed),
                                    expect_one=expect_one, refusal=reply.refusal,
                                    truncated=reply.finish_reason == "length", categories=categories)
            except AnswerError as e:
                usage.setdefault("rejected", []).append(str(e))
                if attempt == 2:
                    raise AnswerError(f"the model's answer was rejected twice; last: {e}") from None
                messages = messages + [
                    {"role": "assistant", "content": reply.text or reply.refusal or "(empty)"},
                    {"role": "user", "content": f"That answer cannot be used: {e} Answer again, only "
                                                "in the required form."}]
        raise AssertionError("unreachable")

    def _send(self, messages: list[dict], usage: dict, deadline: float, **kw):
        counted = request_tokens({"messages": messages, **kw})
        add_usage(usage, counted)
        reply = self.client.complete(messages, max_tokens=kw.pop("max_tokens", self.max_tokens),
                                     deadline=deadline, **kw)
        add_usage(usage, reply.usage)
        usage.setdefault("per_request", []).append(
            {k: counted[k] for k in ("images", "image_tokens", "text_tokens")} | reply.usage)
        return reply

    def _messages(self, text, ctx, sweep, shown, allowed, expect_one, deadline, usage) -> list[dict]:
        """The whole conversation for this turn's request (rebuilt: the API keeps no state)."""
        system, tag = setup_text(self.strategy, shown.n, shown.rows, shown.cols,
                                 360.0 / max(1, len(sweep.views)))
        usage["prompt"] = tag
        msgs = [{"role": "system", "content": system}]
        parts = [self._part(sweep, shown, i) for i in range(len(shown.images))]
        if self.strategy == "sequential":
            msgs += self._rounds(msgs[0], parts, ctx, deadline, usage)
        turns = list(ctx.turns) + [text]
        for j, t in enumerate(turns):
            content = self._turn_text(t, shown, allowed, expect_one, last=j == len(turns) - 1)
            carry = (self.strategy in ("multi", "grid", "strip") and j == 0) or \
                (self.strategy == "focused" and j == len(turns) - 1)
            msgs.append({"role": "user", "content": parts + [{"type": "text", "text": content}]
                         if carry else content})
            if j < len(turns) - 1:
                msgs.append({"role": "assistant", "content": self._past_answer(ctx, j, shown)})
        return msgs

    def _rounds(self, system: dict, parts, ctx, deadline, usage) -> list[dict]:
        """The sequential strategy's image rounds. Played for real before the first VLM turn;
        on later turns rebuilt with OK answers (what the model said then is not kept)."""
        n = len(parts)
        msgs = []
        live = not ctx.turns
        for k, part in enumerate(parts):
            msgs.append({"role": "user", "content": [{"type": "text", "text": f"Image {k + 1} of {n}."}, part]})
            answer = "OK."
            if live:
                reply = self._send([system] + msgs, usage, deadline, max_tokens=10)
                answer = (reply.text or "OK.").strip()[:200]
            msgs.append({"role": "assistant", "content": answer})
        return msgs

    def _turn_text(self, t: str, shown: Shown, allowed, expect_one: bool, last: bool) -> str:
        lines = [f'The person says: "{t.strip()}"']
        if last and self.strategy == "focused":
            lines.append("Marked objects still in question: "
                         f"{', '.join(natural_sorted(set().union(*shown.marked)))}.")
            if shown.hidden:
                more = f" and {len(shown.hidden) - 20} more" if len(shown.hidden) > 20 else ""
                lines.append(f"Also in question but not visible from here: {', '.join(shown.hidden[:20])}{more}.")
        if last and allowed is not None:
            lines.append(f"Only these objects can be meant: {', '.join(natural_sorted(allowed))}. "
                         "Name those among them that fit.")
        if last and expect_one:
            lines.append("Name exactly one object.")
        return "\n".join(lines)

    def _past_answer(self, ctx, j: int, shown: Shown) -> str:
        if j >= len(ctx.resolutions):
            return "(no answer)"
        cands = ctx.resolutions[j].candidates
        if self.strategy == "focused":  # the images it referred to are gone from the history
            return f"Still in question: {', '.join(cands) or 'none'}."
        by_id = ctx.omap.by_id
        picks = [(by_id[c].category, c, next(i + 1 for i, m in enumerate(shown.marked) if c in m))
                 for c in cands if c in by_id and any(c in m for m in shown.marked)]
        return answer_sentences(picks) or "No marked object fits."

    def _part(self, sweep: Sweep, shown: Shown, i: int) -> dict:
        key = (sweep.id, shown.strategy, i, json.dumps(shown.sources[i] if shown.sources else None),
               tuple(sorted(shown.marked[i])), shown.details[i])
        if key not in self._parts:
            if len(self._parts) > 256:
                self._parts.clear()
            self._parts[key] = image_part(shown.images[i], shown.details[i], self.image_format)
        return self._parts[key]

    # ---- the first turn -------------------------------------------------------------------
    def _parse_mission(self, text: str, ctx: DialogueContext, deadline: float, usage: dict) -> MissionSpec:
        """D1 by the LLM (JSON schema). An answer that is not a usable mission falls back to the
        rule-based parser; a model that cannot be reached fails the turn (VLMError)."""
        why = "the LLM mission parse is switched off"
        if self.llm_mission:
            msgs, tag = mission_messages(text, ctx.omap.categories)
            usage["mission_prompt"] = tag
            fmt = {"type": "json_schema", "json_schema": MISSION_SCHEMA}
            reply = self._send(msgs, usage, deadline, response_format=fmt, max_tokens=200)
            try:
                return _mission_from_json(reply.text, ctx.omap)
            except InputError as e:
                why = str(e)
        usage["mission_fallback"] = why
        try:
            from ambinav.language.mission import parse_mission
        except ImportError:
            return MissionSpec(category=_category_in(text, ctx.omap))
        return parse_mission(text)

    # ---- images ---------------------------------------------------------------------------
    def _sweep(self, ctx: DialogueContext) -> Sweep:
        sweeps = self._load_sweeps(ctx.omap)
        if not sweeps:
            raise InputError("no camera views to show the model: give the resolver sweeps= (sweep "
                             f"directories or a folder of them) or set {SWEEPS_ENV}.")
        if ctx.viewpoint is not None:
            return min(sweeps.values(), key=lambda s: math.hypot(s.pose.x - ctx.viewpoint.x,
                                                                 s.pose.y - ctx.viewpoint.y))
        for sp in ctx.omap.snapshot_points:
            if sp.id in sweeps:
                return sweeps[sp.id]
        return next(iter(sweeps.values()))

    def _load_sweeps(self, omap: ObjectMap) -> dict[str, Sweep]:
        if self._sweeps is None:
            arg = self._sweep_arg if self._sweep_arg is not None else omap.extra.get("sweeps")
            if arg is None:
                arg = _env_sweeps()
            if arg is None:  # imported data: the map's colour images are the views
                arg = map_image_sweeps(omap)
            self._sweeps = {s.id: s for s in _sweeps_from(arg)}
        return self._sweeps


@register_resolver("vlm")
def _make_vlm(model: str | None = None, **kwargs) -> VLMResolver:
    return VLMResolver(model, **kwargs)


class HybridResolver:
    """The map resolver narrows, the VLM decides among what it left (see the module docstring)."""

    name = "hybrid"

    def __init__(self, model: str | None = None, *, map_resolver="map", strategy: str | None = None,
                 **kwargs):
        strategy = strategy or os.environ.get(STRATEGY_ENV) or "focused"
        self.map = make_resolver(map_resolver) if isinstance(map_resolver, str) else map_resolver
        self.vlm = VLMResolver(model, strategy=strategy, llm_mission=False, **kwargs)
        self.vlm.name = "hybrid"

    def resolve(self, text: str, ctx: DialogueContext) -> Resolution:
        m = self.map.resolve(text, ctx)
        if m.failed or len(m.candidates) <= 1:
            m.usage = {**m.usage, "requests": m.usage.get("requests", 0), "decided_by": "map"}
            return m
        v = self.vlm.resolve_among(text, ctx, allowed=list(m.candidates), mission=m.mission or ctx.mission)
        usage = add_usage(dict(m.usage), v.usage)
        if v.failed:
            usage["decided_by"] = "map"
            usage["vlm_error"] = v.error
            reply = f"{m.reply} (The vision model gave no usable answer, so I kept these: {v.error})"
            return Resolution(m.candidates, reply, m.question, m.choices, m.mission, m.not_understood,
                              m.confidence, usage=usage)
        usage["decided_by"] = "vlm"
        return Resolution(v.candidates, v.reply, v.question, v.choices, m.mission or v.mission,
                          m.not_understood, usage=usage)


@register_resolver("hybrid")
def _make_hybrid(model: str | None = None, **kwargs) -> HybridResolver:
    return HybridResolver(model, **kwargs)


# ---- helpers ----------------------------------------------------------------------------------
def _first_mission(ctx: DialogueContext) -> MissionSpec | None:
    return next((r.mission for r in ctx.resolutions if r.mission is not None), None)


def _pool(ctx: DialogueContext, mission: MissionSpec | None) -> list[str]:
    """The objects in question before this turn: the last candidates, else the mission's kind."""
    if ctx.candidates:
        return list(ctx.candidates)
    if mission is not None and mission.category:
        same = [o.id for o in ctx.omap.objects if o.category == mission.category]
        if same:
            return same
    return [o.id for o in ctx.omap.objects]


def _picks_a_choice(text: str, ctx: DialogueContext) -> bool:
    """Whether a turn answers the last question by naming exactly one of its choices (a button's
    id or label): then exactly one object is asked for."""
    choices = ctx.resolutions[-1].choices if ctx.resolutions else []
    low = text.lower()
    named = {c["id"] for c in choices
             if re.search(rf"\b{re.escape(str(c['id']).lower())}\b", low)
             or (c.get("label") and str(c["label"]).lower() in low)}
    return len(named) == 1


def _resolution(omap: ObjectMap, answer: Answer, mission, usage) -> Resolution:
    by_id = omap.by_id
    cands = natural_sorted(answer.ids)
    reply = answer_sentences([(by_id[oid].category, oid, img) for _, oid, img in answer.picks])
    question, choices = None, []
    if len(cands) > 1:
        kinds = sorted({by_id[c].category for c in cands})
        kind = kinds[0] if len(kinds) == 1 else "object"
        question = f"Which {kind} do you mean: {', '.join(cands[:-1])} or {cands[-1]}?"
        choices = [{"id": c, "label": " ".join(x for x in (by_id[c].color, by_id[c].category, c) if x)}
                   for c in cands]
    return Resolution(cands, reply, question, choices, mission, usage=usage)


def _mission_from_json(text: str, omap: ObjectMap) -> MissionSpec:
    """A MissionSpec from the LLM's JSON answer; InputError naming what was wrong."""
    m = re.search(r"\{.*\}", text or "", re.DOTALL)
    if not m:
        raise InputError("the mission answer held no JSON object.")
    try:
        d = json.loads(m.group(0))
    except json.JSONDecodeError:
        raise InputError("the mission answer was invalid or truncated JSON.") from None
    if not isinstance(d, dict):
        raise InputError("the mission answer was not a JSON object.")
    action = str(d.get("action") or "go_to").strip().lower().replace(" ", "_")
    if action not in ("go_to", "find", "bring", "take", "wait"):
        action = "go_to"
    try:
        quantity = max(1, int(d.get("quantity") or 1))
    except (TypeError, ValueError):
        quantity = 1
    cat = d.get("category")
    category = _match_category(str(cat), omap) if cat else None
    def opt(k):
        v = d.get(k)
        return None if v in (None, "", "null") else str(v)
    return MissionSpec(action=action, category=category, time=opt("time"), time_text=opt("time_text"),
                       position=opt("position"), destination=opt("destination"), quantity=quantity)


def _match_category(word: str, omap: ObjectMap) -> str:
    """The map's category for a word the LLM gave ("Chairs", "office chair" -> "chair")."""
    w = word.strip().lower()
    cats = omap.categories
    for cand in (w, w.rstrip("s"), w.removesuffix("es"), w.split()[-1] if w.split() else w):
        if cand in cats:
            return cand
    for c in cats:
        if c in w or w in c:
            return c
    return w


def _category_in(text: str, omap: ObjectMap) -> str | None:
    low = text.lower()
    found = [c for c in omap.categories if re.search(rf"\b{re.escape(c)}s?\b", low)]
    return max(found, key=len) if found else None


def _env_sweeps() -> list[str] | None:
    """The sweep directories named in AMBINAV_VLM_SWEEPS (``:``-separated), None when unset."""
    paths = [p for p in os.environ.get(SWEEPS_ENV, "").split(os.pathsep) if p]
    return paths or None


def _check_sweeps(arg) -> None:
    """NotFoundError unless every path in ``arg`` (as _sweeps_from takes it) holds a sweep."""
    if arg is None or isinstance(arg, Sweep):
        return
    if isinstance(arg, dict):
        arg = list(arg.values())
    if isinstance(arg, list | tuple):
        for a in arg:
            _check_sweeps(a)
        return
    path = Path(arg)
    if (path / "sweep.json").is_file() or (path.is_dir() and any((p / "sweep.json").is_file()
                                                                 for p in path.iterdir())):
        return
    raise NotFoundError(f"{path}: neither a sweep directory nor a folder of them.")


def _sweeps_from(arg) -> list[Sweep]:
    """Sweeps from a Sweep, a sweep directory, a folder of sweep directories, or a list of these."""
    if arg is None:
        return []
    if isinstance(arg, Sweep):
        return [arg]
    if isinstance(arg, dict):
        arg = list(arg.values())
    if isinstance(arg, list | tuple):
        return [s for a in arg for s in _sweeps_from(a)]
    path = Path(arg)
    if (path / "sweep.json").is_file():
        return [load_sweep(path)]
    if path.is_dir():
        subs = sorted(p for p in path.iterdir() if (p / "sweep.json").is_file())
        if subs:
            return [load_sweep(p) for p in subs]
    raise NotFoundError(f"{path}: neither a sweep directory nor a folder of them.")
