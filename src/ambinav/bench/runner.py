"""Play a VisDia dataset through Level-1 and a resolver and score it with the paper's metrics.

    ambinav bench run visdia-sim/dataset.json --resolver map --out runs/map-sim

Per space (scene) the object map is built once from all its sweeps and cached under
``out/maps/``; pipeline ids are mapped to scene ids (``extra["scene_id"]`` from the instance
masks, else the nearest scene object within 0.5 m); each item's result is cached under
``out/items/`` so an interrupted run resumes where it stopped.

``mode="interactive"`` lets the robot's clarifying questions be answered by the simulated
user from ground truth, starting from each item's first turn, and reports the turns needed
next to the fixed dialogues.
"""

from __future__ import annotations

import functools
import hashlib
import json
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from ambinav.bench import metrics
from ambinav.bench.dataset import Dataset, Item, load_dataset
from ambinav.errors import AmbinavError, InputError
from ambinav.geometry.camera import Pose2D
from ambinav.mapping.objectmap import MapObject, ObjectMap

MATCH_RADIUS = 0.5  # m: a map object without instance ids is the scene object this close
UNMATCHED = "?"  # prefix of a predicted id that matches no scene object (a false detection)


@dataclass
class RunConfig:
    resolver: str = "map"
    detector: str = "sim"
    segmenter: str | None = None  # None: "sim" with the sim detector, else "depth"
    projection: str = "pinhole"
    mode: str = "fixed"  # or "interactive"
    max_turns: int = 8  # interactive: give up after this many turns
    lambdas: dict = field(default_factory=dict)  # lambda_sr, lambda_as, lambda_ar, lambda_ns

    def __post_init__(self):
        if self.mode not in ("fixed", "interactive"):
            raise InputError(f"unknown mode {self.mode!r}; choose fixed or interactive.")
        if self.projection not in ("pinhole", "paper"):
            raise InputError(f"unknown projection {self.projection!r}; choose pinhole or paper.")
        if self.segmenter is None:
            self.segmenter = "sim" if self.detector == "sim" else "depth"
        bad = set(self.lambdas) - {"lambda_sr", "lambda_as", "lambda_ar", "lambda_ns"}
        if bad:
            raise InputError(f"unknown weight {sorted(bad)[0]!r}; use lambda_sr, lambda_as, lambda_ar, lambda_ns.")
        for key, value in self.lambdas.items():
            if not 0.0 <= float(value) <= 1.0:  # also refuses NaN
                raise InputError(f"--{key.replace('_', '-')} must be between 0 and 1, got {value}.")
        if self.max_turns < 1:
            raise InputError(f"--max-turns must be at least 1, got {self.max_turns}.")

    def map_key(self) -> str:
        """Names a cached object map: the perception settings and the Level-1 code that made it."""
        name = f"{self.detector}-{self.segmenter}-{self.projection}".replace(":", "_").replace("/", "_")
        return f"{name}-{code_stamp(LEVEL1_CODE)}"

    def item_key(self) -> str:
        """What an item's cached result depends on (the weights do not: they are applied later),
        the code that plays it included, so a resumed run never mixes results of older code."""
        d = {"resolver": self.resolver, "map": self.map_key(), "mode": self.mode, "max_turns": self.max_turns,
             "code": code_stamp(DIALOGUE_CODE)}
        return hashlib.sha1(json.dumps(d, sort_keys=True).encode()).hexdigest()[:12]


# The packages whose code a cached map or a cached item result comes from.
LEVEL1_CODE = ("geometry", "perception", "mapping")
DIALOGUE_CODE = ("language", "grounding", "dialogue", "vlm")


@functools.cache
def code_stamp(packages: tuple[str, ...]) -> str:
    """A short hash of the Python sources of ``ambinav.<package>`` for each package."""
    import ambinav

    h = hashlib.sha1()
    root = Path(ambinav.__file__).parent
    for pkg in packages:
        for f in sorted((root / pkg).rglob("*.py")):
            h.update(f.relative_to(root).as_posix().encode())
            h.update(f.read_bytes())
    return h.hexdigest()[:8]


# --- id mapping ----------------------------------------------------------------------------

def scene_id_map(omap: ObjectMap, truth_xy: dict[str, np.ndarray], radius: float = MATCH_RADIUS) -> dict[str, str]:
    """Pipeline id -> scene id. ``truth_xy`` maps scene ids to (2,) footprint centres.

    Several map objects may map to one scene object (a split object); a map object with no
    scene object near it maps to ``"?<id>"`` so it still counts as a wrong prediction.
    """
    ids = list(truth_xy)
    xy = np.array([truth_xy[i] for i in ids]).reshape(-1, 2)
    out = {}
    for o in omap.objects:
        sid = o.extra.get("scene_id")
        if sid is None and len(ids):
            d = np.linalg.norm(xy - o.xy, axis=1)
            j = int(np.argmin(d))
            sid = ids[j] if d[j] <= radius else None
        out[o.id] = sid if sid is not None else f"{UNMATCHED}{o.id}"
    return out


def to_scene_ids(candidates, idmap: dict[str, str]) -> list[str]:
    return sorted({idmap.get(c, f"{UNMATCHED}{c}") for c in candidates})


# --- spaces -------------------------------------------------------------------------------

@dataclass
class Space:
    """What the items of one scene share: the pipeline's map, the id mapping, Level-1 errors."""

    key: str
    omap: ObjectMap
    idmap: dict[str, str]
    level1: dict | None
    seconds: float = 0.0
    # Ground truth for the simulated user: the scene's objects at their true places, named by
    # the pipeline id they were matched to (so the robot's choices and the user's words agree)
    truth_map: ObjectMap | None = None
    truth_ids: dict[str, str] = field(default_factory=dict)  # scene id -> id in truth_map


def load_space(ds: Dataset, item: Item, cfg: RunConfig, out: Path) -> Space:
    """Build (or load from the cache) the object map of an item's scene."""
    t0 = time.perf_counter()
    if item.map is not None:  # imported data: the map is the ground truth, ids are scene ids
        omap = ObjectMap.load(ds.resolve(item.map))
        return Space(item.map, omap, {o.id: o.id for o in omap.objects}, None, truth_map=omap,
                     truth_ids={o.id: o.id for o in omap.objects})
    if item.scene is None or item.render is None:
        raise InputError(f"item {item.id!r} names neither a map nor a scene with its render folder.")
    from ambinav.bench.generate import render_stamp, visible_ids
    from ambinav.mapping.error import TruthObject, match
    from ambinav.mapping.level1 import build_object_map
    from ambinav.mapping.sweep import load_sweep
    from ambinav.sim.scene import load_scene, object_box

    scene = load_scene(ds.resolve(item.scene))
    render = ds.resolve(item.render)
    done = render / "DONE"
    stamp = done.read_text().split() if done.is_file() else []
    if len(stamp) > 1 and stamp[1] != render_stamp(scene, 0, 0).split()[1]:
        raise InputError(f"{render}: rendered from another version of {item.scene}; "
                         "run 'ambinav bench generate' again.")
    sweep_dirs = [render / p.id for p in scene.snapshot_points]
    tag = "-".join(stamp[1:]) if stamp else "nostamp"  # the scene and the renderer that drew it
    cache = out / "maps" / f"{Path(item.render).name}-{cfg.map_key()}-{tag}.json"
    if cache.is_file():
        omap = ObjectMap.load(cache)
    else:
        sweeps = [load_sweep(d) for d in sweep_dirs]
        omap = build_object_map(sweeps, detector=cfg.detector, segmenter=cfg.segmenter,
                                projection=cfg.projection)
        omap.save(cache)
    omap.extra["sweeps"] = [str(d) for d in sweep_dirs]  # for resolvers that look at the views
    truth_xy = {o.id: np.asarray(o.position, float) for o in scene.objects}
    idmap = scene_id_map(omap, truth_xy)
    # Level-1 error over the objects the robot could see (paper Table II)
    seen = visible_ids(sweep_dirs)
    truth = [TruthObject(o.id, o.category, truth_xy[o.id]) for o in scene.objects if o.id in seen]
    pairs = match(omap, truth, MATCH_RADIUS)
    est = np.array([omap.objects[i].xy for i, _ in pairs]).reshape(-1, 2)
    gt = np.array([truth[j].xy for _, j in pairs]).reshape(-1, 2)
    level1 = metrics.level1_errors(est, gt, n_truth=len(truth))
    level1["false_objects"] = len(omap.objects) - len(pairs)
    # the simulated user calls each object by the pipeline id the run scores it under (instance
    # masks), so "the one by chair26" means the same object to the user, the robot and the metric
    names: dict[str, str] = {}
    for o in omap.objects:
        sid = idmap[o.id]
        if not sid.startswith(UNMATCHED):
            names.setdefault(sid, o.id)
    used = set(names.values())
    for i, j in pairs:  # maps without instance masks: matched by distance
        if truth[j].id not in names and omap.objects[i].id not in used:
            names[truth[j].id] = omap.objects[i].id
            used.add(omap.objects[i].id)
    truth_objs = []
    for o in scene.objects:
        if o.id in seen:
            center, size, yaw = object_box(scene, o.id)
            truth_objs.append(MapObject(names.get(o.id, o.id), o.category, center, size,
                                        yaw, color=o.color))
    truth_map = ObjectMap(truth_objs, omap.snapshot_points)
    truth_ids = {o.id: names.get(o.id, o.id) for o in scene.objects if o.id in seen}
    return Space(item.render, omap, idmap, level1, time.perf_counter() - t0, truth_map, truth_ids)


# --- playing ------------------------------------------------------------------------------

def _viewpoint(item: Item, omap: ObjectMap) -> Pose2D | None:
    known = [sp.id for sp in omap.snapshot_points]
    if item.snapshot_point is not None and known and item.snapshot_point not in known:
        raise InputError(f"item {item.id}: snapshot point {item.snapshot_point!r} is not in its scene "
                         f"(it has {', '.join(known)}).")
    vp = item.extra.get("viewpoint")
    if vp is not None:
        return Pose2D.parse(vp, f"item {item.id}: viewpoint")
    return omap.viewpoint(item.snapshot_point)


def play_fixed(item: Item, space: Space, resolver: str) -> dict:
    """Every turn of the item, in order; predictions as scene ids per turn."""
    from ambinav.dialogue.session import DialogueSession

    session = DialogueSession(space.omap, resolver=_resolver(resolver, space), viewpoint=_viewpoint(item, space.omap))
    preds, replies = [], []
    for text in item.texts:
        res = session.turn(text)
        preds.append(to_scene_ids(res.candidates, space.idmap))
        replies.append(res.reply)
    return {"predictions": preds, "replies": replies}


def play_interactive(item: Item, space: Space, resolver: str, max_turns: int) -> dict:
    """The item's first turn, then the simulated user's answers to the robot's questions (and
    corrections of a wrong single answer) until the robot names the target or ``max_turns`` pass."""
    from ambinav.dialogue.session import DialogueSession
    from ambinav.dialogue.simuser import SimulatedUser

    target = space.truth_ids.get(item.target)
    if target is None or space.truth_map is None:
        return {"predictions": [], "texts": [], "success": False, "turns": None,
                "note": "the target is not among the objects the robot could see"}
    viewpoint = _viewpoint(item, space.omap)
    user = SimulatedUser(space.truth_map, target, viewpoint)
    session = DialogueSession(space.omap, resolver=_resolver(resolver, space), viewpoint=viewpoint)
    text, texts, preds = item.texts[0], [], []
    for _ in range(max_turns):
        res = session.turn(text)
        texts.append(text)
        preds.append(to_scene_ids(res.candidates, space.idmap))
        if preds[-1] == [item.target]:
            break
        # a wrong single answer is corrected too: the user sees which object the robot means
        text = user.answer(res)
        if not text:
            break
    success = bool(preds) and preds[-1] == [item.target]
    return {"predictions": preds, "texts": texts, "success": success,
            "turns": len(preds) if success else None}


def _resolver(spec: str, space: Space | None):
    from ambinav.dialogue.base import make_resolver

    return make_resolver(spec)


def score(item: Item, predictions: list[list[str]], **lambdas) -> dict:
    """The item's metrics (None values where the dataset lacks the ids a metric needs)."""
    if item.type == "A":
        return metrics.item_a(predictions, item.target, k=len(item.turns),
                              **{k: v for k, v in lambdas.items() if k in ("lambda_sr", "lambda_as")})
    truth = item.truth
    if truth is None or item.target is None:
        counts = [t.count for t in item.turns]
        err = [abs(len(p) - c) for p, c in zip(predictions, counts, strict=False) if c is not None]
        return {"alpha": len(item.turns), "k": len(item.turns), "AR": None, "NS": None, "T": None,
                "count_error": float(np.mean(err)) if err else None,
                "not_computable": ["AR", "NS", "T"]}
    return metrics.item_b(predictions, truth, item.target,
                          **{k: v for k, v in lambdas.items() if k in ("lambda_ar", "lambda_ns")})


def run_item(item: Item, space: Space, cfg: RunConfig) -> dict:
    t0 = time.perf_counter()
    rec: dict = {"id": item.id, "space": item.space, "type": item.type, "target": item.target,
                 "snapshot_point": item.snapshot_point, "key": cfg.item_key()}
    try:
        played = play_fixed(item, space, cfg.resolver)
        rec.update(predictions=played["predictions"], replies=played["replies"])
        if cfg.mode == "interactive" and item.target is not None:
            rec["interactive"] = play_interactive(item, space, cfg.resolver, cfg.max_turns)
    except AmbinavError as e:  # a resolver that cannot run (no model, server down): say so per item
        rec.update(predictions=[], error=str(e))
    rec["truth"] = item.truth
    rec["texts"] = item.texts
    rec["seconds"] = round(time.perf_counter() - t0, 3)
    return rec


def run_benchmark(dataset: str | Path, out: str | Path, cfg: RunConfig | None = None,
                  progress: Callable[[str, int, int], None] | None = None) -> dict:
    """Run every item (resuming from the cache), write report.json, report.md and the plots."""
    from ambinav.bench.report import write_report

    cfg = cfg or RunConfig()
    ds = load_dataset(dataset)
    if not ds.items:
        raise InputError(f"{dataset}: the dataset has no items to run.")
    _resolver(cfg.resolver, None)  # a resolver that cannot start (no model given) stops here, once
    out = Path(out)
    (out / "items").mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    spaces: dict[str, Space] = {}
    records = []
    map_seconds = 0.0
    for n, item in enumerate(ds.items):
        if progress:
            progress(item.id, n, len(ds.items))
        key = item.map or item.render or item.scene or item.id
        cache = out / "items" / f"{item.id}.json"
        stamp = item_stamp(ds, item)
        rec = _cached(cache, cfg, stamp)
        if rec is None:
            if key not in spaces:
                spaces[key] = load_space(ds, item, cfg, out)
                map_seconds += spaces[key].seconds
            rec = run_item(item, spaces[key], cfg)
            rec["item_stamp"] = stamp
            cache.write_text(json.dumps(rec, indent=1), encoding="utf-8")
        records.append(rec)
    if progress:
        progress("", len(ds.items), len(ds.items))
    level1: dict[str, list] = {}
    for item in ds.items:  # Level-1 statistics need every scene's map, cached or not
        key = item.map or item.render or item.scene or item.id
        if key not in spaces:
            spaces[key] = load_space(ds, item, cfg, out)
        if spaces[key].level1 is not None:
            level1.setdefault(item.space, [])
            if spaces[key] not in level1[item.space]:
                level1[item.space].append(spaces[key])
    report = build_report(ds, records, cfg, level1)
    report["timing"] = {"seconds": round(time.perf_counter() - t0, 1), "mapping_seconds": round(map_seconds, 1)}
    write_report(report, out)
    return report


def item_stamp(ds: Dataset, item: Item) -> str:
    """What an item's result depends on besides the run config: the item itself and the render
    (or map) it is played on, so a regenerated dataset in the same --out is played again."""
    h = hashlib.sha1(json.dumps(item.to_dict(), sort_keys=True).encode())
    done = ds.resolve(item.render) / "DONE" if item.render else None
    if done is not None and done.is_file():
        h.update(done.read_bytes())
    elif item.map is not None and ds.resolve(item.map).is_file():
        h.update(ds.resolve(item.map).read_bytes())
    return h.hexdigest()[:16]


def _cached(path: Path, cfg: RunConfig, stamp: str | None = None) -> dict | None:
    if not path.is_file():
        return None
    try:
        rec = json.loads(path.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError):
        return None  # a half-written file from an interrupted run: play the item again
    if rec.get("key") != cfg.item_key() or "error" in rec:
        return None
    return rec if stamp is None or rec.get("item_stamp") == stamp else None


def build_report(ds: Dataset, records: list[dict], cfg: RunConfig, level1: dict[str, list[Space]]) -> dict:
    """report.json: per-space metrics, per-item predictions and truths, Level-1 statistics."""
    by_id = {it.id: it for it in ds.items}
    items_out, per_space, per_point = [], {}, {}
    for rec in records:
        item = by_id[rec["id"]]
        m = score(item, rec["predictions"], **cfg.lambdas)
        row = {"id": rec["id"], "space": rec["space"], "type": rec["type"], "target": rec["target"],
               "predictions": rec["predictions"], "truth": rec["truth"], "texts": rec.get("texts"),
               "metrics": metrics.round_metrics(m, 4)}
        if "error" in rec:
            row["error"] = rec["error"]
        if "interactive" in rec:
            row["interactive"] = rec["interactive"]
        items_out.append(row)
        per_space.setdefault(item.space, (item.type, []))[1].append(m)
        per_point.setdefault(item.space, {}).setdefault(item.snapshot_point or "-", []).append(m)
    spaces = {}
    for name, (kind, ms) in per_space.items():
        computable = [m for m in ms if m.get("T") is not None]
        agg = metrics.aggregate(computable, kind, **cfg.lambdas)
        agg["n"] = len(ms)
        if len(computable) < len(ms):
            agg["not_computable"] = len(ms) - len(computable)
            errs = [m["count_error"] for m in ms if m.get("count_error") is not None]
            agg["count_error"] = float(np.mean(errs)) if errs else None
        agg["turns"] = float(np.mean([m["k"] for m in ms])) if ms else None
        if len(per_point[name]) > 1:  # the paper reports its larger spaces case by case
            agg["points"] = {pid: metrics.round_metrics(metrics.aggregate(
                [m for m in pm if m.get("T") is not None], kind, **cfg.lambdas))
                for pid, pm in sorted(per_point[name].items())}
        spaces[name] = metrics.round_metrics(agg)
    report = {"dataset": ds.name, "config": asdict(cfg), "spaces": spaces, "items": items_out,
              "relations": relation_breakdown(ds, records), "level1": {},
              "errors": sum("error" in r for r in records)}
    for name, sps in level1.items():
        stats = metrics.error_stats([e for s in sps for e in s.level1["errors"]],
                                    sum(s.level1["n"] for s in sps))
        stats["false_objects"] = sum(s.level1["false_objects"] for s in sps)
        report["level1"][name] = metrics.round_metrics(stats, 4)
    if cfg.mode == "interactive":
        report["interactive"] = interactive_summary(ds, records)
    return report


def relation_breakdown(ds: Dataset, records: list[dict]) -> dict:
    """Per kind of constraint said: how often the turn that said it left exactly the true set,
    counting only turns reached with the right set so far (so a failure is charged once)."""
    by_id = {it.id: it for it in ds.items}
    out: dict[str, dict] = {}
    for rec in records:
        item = by_id[rec["id"]]
        if item.truth is None:
            continue
        for turn, pred, truth in zip(item.turns, rec["predictions"], item.truth, strict=False):
            kind = "+".join(r["kind"] for r in turn.relation or []) or "category"
            s = out.setdefault(kind, {"turns": 0, "right": 0})
            s["turns"] += 1
            if set(pred) != set(truth):
                break
            s["right"] += 1
    return dict(sorted(out.items(), key=lambda kv: -kv[1]["turns"]))


def interactive_summary(ds: Dataset, records: list[dict]) -> dict:
    """Per space: success rate and mean turns with the simulated user, against the fixed dialogues."""
    by_id = {it.id: it for it in ds.items}
    out: dict[str, dict] = {}
    for rec in records:
        inter = rec.get("interactive")
        if inter is None:
            continue
        item = by_id[rec["id"]]
        preds = rec["predictions"]
        fixed_turn = next((i + 1 for i, p in enumerate(preds) if p == [item.target]), None)
        if item.type == "B":  # type B counts only when the final turn is right
            fixed_turn = len(item.turns) if preds and preds[-1] == [item.target] else None
        s = out.setdefault(item.space, {"n": 0, "success": [], "turns": [], "fixed_success": [],
                                        "fixed_turns": []})
        s["n"] += 1
        s["success"].append(inter["success"])
        if inter["success"]:
            s["turns"].append(inter["turns"])
        s["fixed_success"].append(fixed_turn is not None)
        if fixed_turn is not None:
            s["fixed_turns"].append(fixed_turn)
    summary = {}
    for name, s in out.items():
        summary[name] = metrics.round_metrics({
            "n": s["n"],
            "success_rate": float(np.mean(s["success"])),
            "mean_turns": float(np.mean(s["turns"])) if s["turns"] else None,
            "fixed_success_rate": float(np.mean(s["fixed_success"])),
            "fixed_mean_turns": float(np.mean(s["fixed_turns"])) if s["fixed_turns"] else None,
        })
    return summary
