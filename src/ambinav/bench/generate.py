"""The VisDia-Sim dataset generator: scenes, renders and dialogue items with exact ground truth.

    ambinav bench generate --out visdia-sim [--scale 2]

Per space it writes the scene spec, renders the sweeps and maps, finds which objects the
robot can see (instance masks), and builds dialogue items like the paper's:

- type A: D1 already names one object, but only by a relation that is hard to see
  ("the chair closest to the whiteboard"); each later turn adds another fact about it;
- type B: D1 covers n_1 > 1 objects ("Please go to the chair."); each turn narrows the set
  until n_k = 1.

The candidate set of every turn is computed from the scene geometry (``relations``), never
typed, and each relation is only said when it is clear with a margin.
"""

from __future__ import annotations

import hashlib
import json
import random
from collections import Counter
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ambinav.bench import phrases
from ambinav.bench.dataset import Dataset, Item, Turn, save_dataset
from ambinav.bench.relations import SPOKEN_COLORS, Constraint, SceneGeometry
from ambinav.errors import InputError
from ambinav.sim.scene import SceneSpec, as_scene

# The paper's VisDia: (space, dialogue type, items per scene). Snapshot points come with the scene.
STANDARD_PLAN: list[tuple[str, str, int]] = [
    ("meeting-room-1", "A", 10),
    ("office", "A", 15),
    ("meeting-room-2", "B", 15),
    ("classroom", "B", 5),
    ("cafeteria", "B", 20),
]
SHORT = {"meeting-room-1": "mr1", "office": "off", "meeting-room-2": "mr2", "classroom": "cls",
         "cafeteria": "caf"}
# Fraction of one view's pixels an object must cover in some view to count as seen: the sim
# detector's 30 pixels of a 640 x 480 view.
MIN_VISIBLE_SHARE = 30 / (640 * 480)
# ... and this many of them with a depth reading: the fewest points Level-1 places an object by.
MIN_MEASURED_SHARE = 12 / (640 * 480)
# A landmark the speaker steers by must be plainly in the robot's view, not a speck: about
# 20 x 20 measured pixels of a 640 x 480 view.
MIN_LANDMARK_SHARE = 400 / (640 * 480)
NTH_MAX_SET = 6  # nobody counts "the fifth chair from the left" in a row of twelve
MIN_ANCHOR_SIZE = 0.3  # m; smaller things (a mug, a book) are poor landmarks to steer by
ADJECTIVE_KINDS = ("color", "tall", "big", "small", "shape")


@dataclass
class _Plan:
    """One dialogue being built: the target, constraints said so far, and the candidate sets."""

    target: str
    turns: list[tuple[list[Constraint | None], list[str]]]


# The simulator modules a render depends on: a render made by older code is made again.
RENDER_SOURCES = ("world.py", "objects.py", "textures.py", "render.py", "noise.py", "lidar.py", "scene.py")


def render_stamp(scene: SceneSpec, width: int, height: int) -> str:
    """What a render folder was made from: image size, a hash of the scene spec, and one of the
    simulator code that rendered it ("640x480 <scene> r<code>")."""
    import ambinav.sim

    digest = hashlib.sha1(json.dumps(scene.to_dict(), sort_keys=True).encode()).hexdigest()[:16]
    code = hashlib.sha1()
    for name in RENDER_SOURCES:
        path = Path(ambinav.sim.__file__).with_name(name)
        if path.is_file():
            code.update(path.read_bytes())
    return f"{width}x{height} {digest} r{code.hexdigest()[:8]}"


def visible_pixels(sweep_dirs: Iterable[str | Path], min_share: float = MIN_VISIBLE_SHARE) -> dict[str, float]:
    """Scene id -> the largest share of one view's pixels it covers *with a depth reading*, over
    the views where it covers at least ``min_share`` in all (where a detector finds it).

    Only measured pixels place an object on a map: one the colour camera shows beyond the depth
    sensor's range (a door 12 m down a cafeteria) is not there for the robot. Views without a
    depth file count every instance pixel as measured.
    """
    import cv2

    best: dict[str, float] = {}
    for d in map(Path, sweep_dirs):
        table_path = d / "instances.json"
        if not table_path.is_file():
            continue
        table = {int(k): v for k, v in json.loads(table_path.read_text(encoding="utf-8")).items()}
        for png in sorted(d.glob("instances_*.png")):
            inst = cv2.imread(str(png), cv2.IMREAD_UNCHANGED)
            if inst is None:
                continue
            flat = inst.reshape(-1).astype(np.int64)
            measured = flat
            depth_path = d / png.name.replace("instances_", "depth_").replace(".png", ".npy")
            if depth_path.is_file():
                depth = np.load(depth_path).reshape(-1)
                if depth.shape == flat.shape:
                    measured = np.where(np.isfinite(depth) & (depth > 0), flat, 0)
            counts = np.bincount(flat) / flat.size
            got = np.bincount(measured, minlength=len(counts)) / flat.size
            for v in np.flatnonzero(counts >= min_share):
                if int(v) in table:
                    sid = table[int(v)]
                    best[sid] = max(best.get(sid, 0.0), float(got[v]))
    return best


def visible_ids(sweep_dirs: Iterable[str | Path], min_share: float = MIN_VISIBLE_SHARE) -> set[str]:
    """Scene ids the robot could map: found by a detector in some view (``min_share``) with
    enough depth readings there to be placed (``MIN_MEASURED_SHARE``)."""
    return {sid for sid, share in visible_pixels(sweep_dirs, min_share).items() if share >= MIN_MEASURED_SHARE}


class ItemBuilder:
    """Builds dialogue items for one scene and one snapshot point."""

    def __init__(self, scene: SceneSpec | dict, point_id: str, observable: set[str] | None = None,
                 rng: random.Random | None = None, landmarks: set[str] | None = None):
        """``observable``: scene ids the robot could see (targets and candidates come from them);
        ``landmarks``: those seen well enough to be named as anchors (default: ``observable``)."""
        self.scene = as_scene(scene)
        self.point = self.scene.point(point_id)
        self.geo = SceneGeometry.from_scene(self.scene, viewpoint=self.point.pose)
        self.rng = rng or random.Random(0)
        ids = [o.id for o in self.scene.objects]
        self.observable = [i for i in ids if observable is None or i in observable]
        self.landmarks = set(self.observable) if landmarks is None else set(landmarks) & set(self.observable)
        self.members: dict[str, list[str]] = {}
        for oid in self.observable:
            self.members.setdefault(self.geo.category[self.geo.index[oid]], []).append(oid)
        self.geo.set_observable(self.observable)
        self.anchors = self._anchors()
        # categories said as "a window": several, all seen plainly, all big enough to steer by
        self.groups = []
        for cat, ids in self.members.items():
            in_room = [o for o in self.scene.objects if o.category == cat]
            if len(ids) >= 2 and len(in_room) == len(ids) and all(i in self.landmarks for i in ids) \
                    and min(max(o.size) for o in in_room) >= MIN_ANCHOR_SIZE:
                self.groups.append(cat)

    # --- anchors ----------------------------------------------------------------------

    def _anchors(self) -> dict[str, str]:
        """Objects a speaker can name without ambiguity -> their noun phrase ("the red sofa").

        Unique in the whole room (not only among the objects the robot saw), so "the potted
        plant" is never said when another one stands out of the robot's sight.
        """
        out: dict[str, str] = {}
        in_room: dict[str, list[str]] = {}
        for o in self.scene.objects:
            in_room.setdefault(o.category, []).append(o.id)
        seen = self.landmarks
        for cat, ids in in_room.items():
            word = phrases.category_word(cat)
            if any(max(self.scene.by_id[i].size) < MIN_ANCHOR_SIZE for i in ids):
                continue  # "the laptop" must not be mistaken for a smaller one
            if len(ids) == 1:
                if ids[0] in seen:
                    out[ids[0]] = f"the {word}"
                continue
            colors = [self.geo.color[self.geo.index[i]] for i in ids]
            for oid, col in zip(ids, colors, strict=True):
                if oid in seen and col in SPOKEN_COLORS and colors.count(col) == 1:
                    # only when no other member could pass for that colour
                    if self.geo.filter_set(Constraint("color", value=col), ids) == [oid]:
                        out[oid] = f"the {col} {word}"
        return out

    # --- constraints ------------------------------------------------------------------

    def options(self, target: str, ids: list[str]) -> list[tuple[Constraint, list[str]]]:
        """Every clear constraint that is true of ``target`` within ``ids``, with what it leaves."""
        g, t = self.geo, self.geo.index[target]
        cands: list[Constraint] = [Constraint("color", value=g.color[t]), Constraint("tall"),
                                   Constraint("big"), Constraint("small")]
        if g.shape[t] is not None:
            cands.append(Constraint("shape", value=g.shape[t]))
        for cat in self.groups:
            if cat != g.category[t]:
                cands += [Constraint("near_any", value=cat), Constraint("closest_any", value=cat)]
        for a in self.anchors:
            if a == target or g.category[g.index[a]] == g.category[t]:
                continue
            cands += [Constraint(k, anchor=a) for k in ("near", "left_of", "right_of", "closest", "farthest")]
            if g.on[t] == a:
                cands.append(Constraint("on", anchor=a))
        if len(ids) <= NTH_MAX_SET:
            cands += [Constraint(k, value=n) for k in ("nth_left", "nth_right") for n in (1, 2, 3)
                      if n <= len(ids)]
        out = []
        for c in cands:
            kept = g.holds(c, target, ids)
            if kept is not None:
                out.append((c, sorted(kept)))
        return out

    # --- phrasing ---------------------------------------------------------------------

    def _np(self, c: Constraint | None, cat: str, many: bool = False) -> str:
        return phrases.noun_phrase(self.rng, c, cat, self.anchors.get(c.anchor) if c else None, many=many)

    def _pred(self, c: Constraint, cat: str) -> str:
        return phrases.predicate(self.rng, c, cat, self.anchors.get(c.anchor))

    # --- items ------------------------------------------------------------------------

    def targets(self, min_members: int = 2) -> list[str]:
        return [i for cat, ids in self.members.items() if len(ids) >= min_members for i in ids]

    def choose_target(self, min_members: int = 2, used: Counter | None = None) -> str | None:
        """A target object, its category weighted by its count squared (mostly chairs, as in the
        paper), objects already used as targets (``used``) less likely."""
        cats = [c for c, ids in self.members.items() if len(ids) >= min_members]
        if not cats:
            return None
        cat = self.rng.choices(cats, weights=[len(self.members[c]) ** 2 for c in cats])[0]
        ids = self.members[cat]
        used = used or Counter()
        return self.rng.choices(ids, weights=[1.0 / (1 + 3 * used[i]) for i in ids])[0]

    def type_a(self, target: str, k: int) -> list[Turn] | None:
        """D1 names ``target`` uniquely; k - 1 more turns add facts that are also true of it."""
        cat = self.geo.category[self.geo.index[target]]
        members = self.members[cat]
        opts = self.options(target, members)
        openings: list[list[Constraint]] = [[c] for c, kept in opts
                                            if kept == [target] and c.kind not in ADJECTIVE_KINDS]
        # "the black chair closest to the door": an adjective narrows, a relation picks
        for adj, kept in opts:
            if adj.kind in ADJECTIVE_KINDS and len(kept) > 1:
                openings += [[adj, c] for c, k2 in self.options(target, kept)
                             if c.superlative and k2 == [target]]
        if not openings:
            # a colour alone is too easy to be a type-A opening, but better than no item
            openings = [[c] for c, kept in opts if kept == [target]]
        if not openings:
            return None
        first = self.rng.choice(openings)
        said = {(c.kind, c.anchor) for c in first}
        more = [c for c, _ in opts if (c.kind, c.anchor) not in said]
        self.rng.shuffle(more)
        more = more[: k - 1]
        if not more:
            return None
        if len(first) == 2:
            np_text = phrases.noun_phrase(self.rng, first[1], cat, self.anchors.get(first[1].anchor), adjective=first[0])
        else:
            np_text = self._np(first[0], cat)
        turns = [Turn(phrases.first_turn(self.rng, np_text), [target], relation=[c.to_dict() for c in first])]
        for i, c in enumerate(more, start=2):
            text = phrases.later_turn_a(self.rng, self._pred(c, cat), cat, last=i == len(more) + 1)
            turns.append(Turn(text, [target], relation=[c.to_dict()]))
        return turns

    def type_b(self, target: str, k: int) -> list[Turn] | None:
        """D1 covers n_1 > 1 objects with ``target`` among them; each turn narrows; the last leaves it alone."""
        cat = self.geo.category[self.geo.index[target]]
        members = sorted(self.members[cat])
        first: Constraint | None = None
        current = members
        if len(members) > 12 or self.rng.random() < 0.3:
            wide = [(c, kept) for c, kept in self.options(target, members)
                    if not c.superlative and 1 < len(kept) < len(members)]
            if wide:
                first, current = self.rng.choice(wide)
        if len(current) < 2:
            return None
        turns = [Turn(phrases.first_turn(self.rng, self._np(first, cat, many=True)), list(current),
                      relation=[] if first is None else [first.to_dict()])]
        used = {first} if first else set()
        while len(current) > 1:
            opts = [(c, kept) for c, kept in self.options(target, current)
                    if c not in used and len(kept) < len(current)]
            if not opts:
                return None
            last_turn = len(turns) + 1 >= k
            final = [(c, kept) for c, kept in opts if kept == [target]]
            narrowing = [(c, kept) for c, kept in opts if len(kept) > 1]
            pool = final if (last_turn or not narrowing) and final else narrowing or final
            c, kept = self.rng.choice(pool)
            used.add(c)
            current = kept
            turns.append(Turn(phrases.later_turn_b(self.rng, c, cat, self.anchors.get(c.anchor),
                                                   many=len(current) > 1),
                              list(current), relation=[c.to_dict()]))
            if len(turns) > k + 1:
                return None
        return turns


def generate_items(scene: SceneSpec | dict, kind: str, n: int, *, seed: int = 0,
                   observable: set[str] | None = None, landmarks: set[str] | None = None,
                   prefix: str | None = None,
                   scene_path: str | None = None, render_path: str | None = None) -> list[Item]:
    """``n`` dialogue items of type ``kind`` ("A" or "B") over the scene's snapshot points, in turn.

    Raises InputError when the scene cannot give that many distinct items (too few objects
    of one category, no nameable landmarks).
    """
    sc = as_scene(scene)
    if kind not in ("A", "B"):
        raise InputError(f"dialogue type must be 'A' or 'B', got {kind!r}.")
    if not sc.snapshot_points:
        raise InputError(f"scene {sc.name!r} has no snapshot point to speak from.")
    rng = random.Random(f"{sc.name}:{seed}:{kind}")
    builders = [ItemBuilder(sc, p.id, observable, rng, landmarks) for p in sc.snapshot_points]
    prefix = prefix or SHORT.get(sc.name, sc.name)
    items: list[Item] = []
    seen: set[tuple] = set()
    used: Counter = Counter()
    attempts = 0
    while len(items) < n:
        attempts += 1
        if attempts > 60 * n + 200:
            raise InputError(f"scene {sc.name!r} (seed {seed}) gave only {len(items)} distinct type-{kind} "
                             f"items of {n}: too few similar objects or landmarks.")
        b = builders[len(items) % len(builders)]
        target = b.choose_target(used=used)
        if target is None:
            continue
        # a category that is hard to talk about (149 chairs) gets a few tries before another is drawn
        cat = b.geo.category[b.geo.index[target]]
        tries = [target] + rng.sample(b.members[cat], min(8, len(b.members[cat])))
        n_members = len(b.members[cat])
        fallback = None
        for target in tries:
            if kind == "A":
                turns = b.type_a(target, rng.choice([2, 3, 3, 4, 4, 5]))
            else:
                turns = b.type_b(target, rng.choice([3, 3, 4] if n_members > 6 else [2, 3, 3]))
            # many look-alikes call for a gradual narrowing, as in the paper: two turns only as a fallback
            if turns is not None and kind == "B" and n_members > 6 and len(turns) < 3:
                fallback, turns = fallback or (target, turns), None
            if turns is not None:
                break
        if turns is None and fallback is not None:
            target, turns = fallback
        if turns is None:
            continue
        # the same facts about the same target from another point would be the same dialogue
        key = (target, tuple(json.dumps(t.relation, sort_keys=True) for t in turns))
        if key in seen:
            continue
        seen.add(key)
        used[target] += 1
        items.append(Item(f"{prefix}-{kind.lower()}-{len(items) + 1:02d}", sc.name, kind, target, turns,
                          scene=scene_path, snapshot_point=b.point.id, render=render_path,
                          extra={"seed": seed, "viewpoint": list(b.point.pose)}))
    return items


def generate_dataset(out: str | Path, scale: int = 1, *, width: int = 640, height: int = 480,
                     plan: list[tuple[str, str, int]] | None = None,
                     scene_factory: Callable[[str, int], dict] | None = None,
                     progress: Callable[[str, int, int], None] | None = None) -> Dataset:
    """Write the VisDia-Sim dataset to ``out``: scenes/, render/, dataset.json.

    ``scale`` N makes N times more items from scenes of other seeds (seeds 0..N-1).
    Rendering is skipped for a scene whose render folder is already complete.
    ``progress(label, done, total)`` reports each rendered view of a scene.
    ``scene_factory(space, seed)`` makes the scene spec (default: the simulator's generator).
    """
    from ambinav.sim.render import render_scene
    from ambinav.sim.scene import save_scene

    if scale < 1:
        raise InputError(f"--scale must be at least 1, got {scale}.")
    if scene_factory is None:
        from ambinav.sim.generate import generate_scene as scene_factory
    out = Path(out)
    plan = plan or STANDARD_PLAN
    items: list[Item] = []
    for space, kind, n in plan:
        for seed in range(scale):
            stem = space if seed == 0 else f"{space}-s{seed}"
            scene = as_scene(scene_factory(space, seed))
            scene_rel = f"scenes/{stem}.json"
            save_scene(scene, out / scene_rel)
            render_rel = f"render/{stem}"
            render_dir = out / render_rel
            done = render_dir / "DONE"
            stamp = render_stamp(scene, width, height)
            if not (done.is_file() and done.read_text() == stamp):
                report = None if progress is None else (lambda d, t, _p, s=stem: progress(s, d, t))
                render_scene(scene, render_dir, width=width, height=height, progress=report)
                done.write_text(stamp)
            shares = visible_pixels(render_dir / p.id for p in scene.snapshot_points)
            seen = {i for i, share in shares.items() if share >= MIN_MEASURED_SHARE}
            plain = {i for i, share in shares.items() if share >= MIN_LANDMARK_SHARE}
            prefix = SHORT.get(space, space) + ("" if seed == 0 else f"-s{seed}")
            items += generate_items(scene, kind, n, seed=seed, observable=seen, landmarks=plain, prefix=prefix,
                                    scene_path=scene_rel, render_path=render_rel)
    ds = Dataset("visdia-sim", items, 1, out, {"scale": scale, "image_size": [width, height]})
    save_dataset(ds, out / "dataset.json")
    return ds
