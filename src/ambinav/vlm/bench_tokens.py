"""What the VLM strategies would cost on a dataset: real request payloads, counted, never sent.

    ambinav bench tokens visdia-sim/dataset.json --json

Every dialogue is played turn by turn through the real ``vlm`` resolver under each strategy
(``multi`` at high detail on every turn -- the paper's protocol -- and ``focused``). A replay
client stands in for the model: it answers each request with the ground-truth candidates of
the turn, in the paper's sentence format, among the ids the request actually marks, so every
turn's request (history included) is the one a real model would receive. Image and text
tokens are counted on those payloads with the GPT-4o rule (ambinav.vlm.tokens).

``target_shown``: the share of turns, among those whose target the ``multi`` views show at
all, in which the target is marked with at least half its box inside an image the strategy
sent; ``target_turns`` is how many such turns there were (a target that Level-1 missed, or
that the item's snapshot point does not see, is in none).
"""

from __future__ import annotations

import json
import tempfile
from collections.abc import Callable
from pathlib import Path

from ambinav.dialogue.base import DialogueContext
from ambinav.errors import InputError
from ambinav.mapping.sweep import load_sweep, map_image_sweeps
from ambinav.vlm.client import Completion
from ambinav.vlm.prompts import answer_sentences
from ambinav.vlm.resolver import VLMResolver
from ambinav.vlm.tokens import add_usage, tokenizer_name

STRATEGY_PLAN = {"multi": "high", "focused": "auto"}


class ReplayClient:
    """Answers as a perfect model would: the turn's ground-truth ids that the request marks."""

    def __init__(self):
        self.resolver: VLMResolver | None = None
        self.truth: list[str] = []
        self.category: str | None = None
        self.not_shown = 0

    def complete(self, messages, *, response_format=None, max_tokens=300, deadline=None) -> Completion:
        if response_format is not None or "into a mission" in str(messages[0].get("content", "")):
            return Completion(json.dumps({"action": "go_to", "category": self.category, "time": None,
                                          "time_text": None, "position": None, "destination": None,
                                          "quantity": 1}))
        shown = self.resolver.last_shown
        if len(messages) and isinstance(messages[-1].get("content"), list) and \
                str(messages[-1]["content"][0].get("text", "")).startswith("Image "):
            return Completion("OK.")  # a sequential image round
        picks = [(self.category or "object", oid, i + 1) for oid in self.truth
                 for i in [next((k for k, m in enumerate(shown.marked) if oid in m), None)] if i is not None]
        if not picks:  # the truth is not in these images: name what is marked, so the dialogue goes on
            self.not_shown += 1
            by = {o.id: o.category for o in self.resolver_map.objects}
            picks = [(by.get(oid, "object"), oid, i + 1) for i, m in enumerate(shown.marked) for oid in sorted(m)
                     if by.get(oid) == self.category][:8] or \
                [(by.get(oid, "object"), oid, i + 1) for i, m in enumerate(shown.marked) for oid in sorted(m)][:1]
        return Completion(answer_sentences(picks))


def replay_resolver(omap, sweeps, strategy: str, detail: str) -> VLMResolver:
    """A ``vlm`` resolver whose model is a ReplayClient (one per space: encoded images are reused)."""
    client = ReplayClient()
    resolver = VLMResolver(strategy=strategy, detail="high" if detail == "auto" else detail,
                           sweeps=sweeps, client=client)
    client.resolver, client.resolver_map = resolver, omap
    return resolver


def play_dialogue(resolver: VLMResolver, omap, texts: list[str], truth: list[list[str]],
                  target: list[str], category: str | None, viewpoint) -> dict:
    """Play one dialogue through a replay resolver; usage summed, and where the target was shown."""
    client = resolver.client
    client.category, client.not_shown = category, 0
    ctx = DialogueContext(omap, viewpoint)
    usage: dict = {}
    shown_per_turn, failed = [], 0
    for text, ids in zip(texts, truth, strict=True):
        client.truth = ids
        res = resolver.resolve(text, ctx)
        failed += res.failed
        add_usage(usage, {k: v for k, v in res.usage.items() if k in
                          ("requests", "images", "image_tokens", "text_tokens")})
        shown = resolver.last_shown
        shown_per_turn.append(shown is not None and bool(target) and any(
            vis.get(t, 0.0) >= 0.5 for vis in shown.visible for t in target))
        ctx.turns.append(text)
        ctx.resolutions.append(res)
        if res.mission is not None:
            ctx.mission = res.mission
    return {"usage": usage, "turns": len(texts), "target_shown": shown_per_turn,
            "failed_turns": failed, "truth_not_shown": client.not_shown}


def token_report(dataset: str | Path, cache: str | Path | None = None, strategies: dict | None = None,
                 progress: Callable[[str], None] | None = None) -> dict:
    """Play every dialogue of a VisDia dataset under each strategy; the JSON the command prints."""
    from ambinav.bench.dataset import load_dataset
    from ambinav.bench.runner import RunConfig, load_space

    ds = load_dataset(dataset)
    plan = strategies or STRATEGY_PLAN
    cache = Path(cache) if cache else Path(tempfile.gettempdir()) / "ambinav-bench-tokens"
    cfg = RunConfig()
    spaces: dict[str, object] = {}
    sums = {s: {"image_tokens": 0, "text_tokens": 0, "requests": 0, "images": 0, "turns": 0,
                "target_turns": 0, "target_visible_turns": 0, "failed_turns": 0, "truth_not_shown": 0}
            for s in plan}
    reference = "multi" if "multi" in plan else next(iter(plan))
    dialogues = 0
    for n, item in enumerate(ds.items):
        if item.truth is None:
            continue  # an imported item without ids per turn cannot be replayed
        key = item.map or item.render or item.scene
        if key not in spaces:
            space = load_space(ds, item, cfg, cache)
            sweeps = [load_sweep(p) for p in _sweep_paths(ds, item, space.omap)] or map_image_sweeps(space.omap)
            if not sweeps:
                raise InputError(f"item {item.id!r}: its object map names no sweeps to show a VLM.")
            spaces[key] = (space, {s: replay_resolver(space.omap, sweeps, s, d) for s, d in plan.items()})
        space, resolvers = spaces[key]
        omap = space.omap
        by_scene: dict[str, list[str]] = {}
        for pid, sid in space.idmap.items():
            by_scene.setdefault(sid, []).append(pid)
        truth = [sorted(p for s in ids for p in by_scene.get(s, [])) for ids in item.truth]
        target = by_scene.get(item.target, []) if item.target else []
        category = omap.get(target[0]).category if target else None
        viewpoint = omap.viewpoint(item.snapshot_point)
        played = {s: play_dialogue(resolvers[s], omap, item.texts, truth, target, category, viewpoint)
                  for s in plan}
        seen = played[reference]["target_shown"]  # turns whose target the reference views show
        for strategy, r in played.items():
            s = sums[strategy]
            for k in ("image_tokens", "text_tokens", "requests", "images"):
                s[k] += r["usage"].get(k, 0)
            for k in ("turns", "failed_turns", "truth_not_shown"):
                s[k] += r[k]
            s["target_turns"] += sum(seen)
            s["target_visible_turns"] += sum(a and b for a, b in zip(seen, r["target_shown"], strict=True))
        dialogues += 1
        if progress:
            progress(f"{n + 1}/{len(ds.items)} {item.id}")
    if not dialogues:
        raise InputError(f"{dataset}: no item with ground-truth ids per turn to replay.")
    out = {"dataset": ds.name, "dialogues": dialogues, "tokenizer": tokenizer_name(), "strategies": {}}
    for strategy, s in sums.items():
        out["strategies"][strategy] = {
            "detail": plan[strategy], "image_tokens": s["image_tokens"],
            "per_dialogue": round(s["image_tokens"] / dialogues, 1),
            "text_tokens": s["text_tokens"], "text_per_dialogue": round(s["text_tokens"] / dialogues, 1),
            "requests": s["requests"], "images": s["images"], "turns": s["turns"],
            "target_shown": round(s["target_visible_turns"] / s["target_turns"], 4) if s["target_turns"] else None,
            "target_turns": s["target_turns"],
            "failed_turns": s["failed_turns"], "truth_not_shown": s["truth_not_shown"]}
    st = out["strategies"]
    if "multi" in st and "focused" in st:
        out["ratio"] = round(st["multi"]["image_tokens"] / max(1, st["focused"]["image_tokens"]), 3)
    return out


def _sweep_paths(ds, item, omap) -> list[Path]:
    """The sweep directories behind an item's map: the render folder, else the map's "sweeps"."""
    named = [Path(p) for p in omap.extra.get("sweeps") or []]
    if item.map:  # an imported map names its sweeps relative to its own file
        base = ds.resolve(item.map).parent
        named = [p if p.is_absolute() else base / p for p in named]
    return named
