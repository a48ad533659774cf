"""``ambinav demo``: the whole pipeline on the built-in meeting room, in under a minute.

    ambinav demo --out out/demo          # then open out/demo/report.html

Generate meeting-room-1, render its sweep and LiDAR map, build the object map with the offline
SSD detector and depth masks (the simulator's masks only for categories no offline model
knows, and it says which), play a dialogue in which the robot asks a clarifying question and
a simulated user who knows the true room answers, queue the mission, plan, and drive the
simulated robot there. Writes ``report.html`` (views, map, paths, transcript, timings) and
``summary.json``.
"""

from __future__ import annotations

import html
import json
import math
import time
from collections.abc import Callable
from pathlib import Path

import cv2
import numpy as np

from ambinav.errors import InputError
from ambinav.web.pipeline import map_room, render_room, truth_map

OPENING = "Please go to the {category}."
MAX_TURNS = 5


class Stages:
    """Wall-clock seconds per named stage, in order."""

    def __init__(self, on_start: Callable[[str], None] | None = None):
        self.seconds: dict[str, float] = {}
        self.on_start = on_start

    def __call__(self, name: str):
        return _Stage(self, name)


class _Stage:
    def __init__(self, stages: Stages, name: str):
        self.stages, self.name = stages, name

    def __enter__(self):
        if self.stages.on_start:
            self.stages.on_start(self.name)
        self.t0 = time.perf_counter()

    def __exit__(self, *exc):
        self.stages.seconds[self.name] = round(time.perf_counter() - self.t0, 3)


def play_dialogue(omap, truth, truth_ids: dict[str, str], category: str = "chair",
                  max_turns: int = MAX_TURNS) -> tuple[str, object, list[str]]:
    """Pick a target the robot mapped (a ``category`` object the simulated user can single
    out after one clarifying question) and play the dialogue.

    Returns (the target's map id, the DialogueSession, the user's turns).
    """
    from ambinav.dialogue.session import DialogueSession
    from ambinav.dialogue.simuser import SimulatedUser

    mapped = {o.id for o in omap.objects}
    # a target the robot mapped as what it truly is (a detector may call a sofa a chair)
    pool = sorted({name for name in truth_ids.values() if name in mapped
                   and omap.get(name).category == category and truth.get(name).category == category})
    if len(pool) < 2:
        raise InputError(f"the map holds {len(pool)} {category}(s); the demo needs two or more to be ambiguous.")
    best = None
    for target in pool:
        user = SimulatedUser(truth, target)
        session = DialogueSession(omap, "map", max_turns=max_turns)
        said = [OPENING.format(category=category)]
        res = session.turn(said[0])
        # the user answers the robot's questions, and corrects it when it settles on another one
        while session.target != target and not session.done:
            said.append(user.answer(res))
            res = session.turn(said[-1])
        if session.target == target:
            if len(said) == 2:
                return target, session, said
            if best is None or len(said) < len(best[2]):
                best = (target, session, said)
    if best is None:
        raise InputError(f"no {category} of the map could be singled out in {max_turns} turns.")
    return best


def run_demo(out: str | Path, *, space: str = "meeting-room-1", seed: int = 0, perception: str = "ssd",
             width: int = 640, height: int = 480, on_stage: Callable[[str], None] | None = None) -> dict:
    """Run every stage; write report.html and summary.json into ``out``; return the summary."""
    from ambinav.mapping.occupancy import OccupancyGrid
    from ambinav.mapping.sweep import load_sweep
    from ambinav.mission.execute import MapCache, check_mission
    from ambinav.mission.model import Mission, parse_when
    from ambinav.mission.scheduler import Scheduler
    from ambinav.navigation.base import make_navigator
    from ambinav.navigation.planner import path_length, plan
    from ambinav.sim.generate import generate_scene
    from ambinav.sim.scene import load_scene
    from ambinav.web.robot import Robot, mission_executor

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    stage = Stages(on_stage)
    t_all = time.perf_counter()
    with stage("generate"):
        spec = generate_scene(space, seed)
    with stage("render"):
        sweep_dirs = render_room(spec, out / "render", width=width, height=height)
        scene_path = out / "render" / "scene.json"
        scene = load_scene(scene_path)
    with stage("map"):
        sweeps = [load_sweep(p) for p in sweep_dirs]
        omap, notes = map_room(sweeps, perception)
        omap.extra["sweeps"] = [str(p) for p in sweep_dirs]
        map_path = omap.save(out / "objects.json")
    with stage("dialogue"):
        truth, truth_ids = truth_map(scene, omap)
        target, session, said = play_dialogue(omap, truth, truth_ids)
    grid_path = out / "render" / "map.yaml"
    for p in out.glob("missions.db*"):
        p.unlink()  # a fresh queue each run
    with stage("mission"):
        sched = Scheduler(out / "missions.db")
        cache = MapCache(omap, grid_path)
        spec_m = session.mission
        mission = sched.add(Mission(target=target, action=_action(spec_m.action if spec_m else None),
                                    time=parse_when(spec_m.time) if spec_m and spec_m.time else None,
                                    position=spec_m.position if spec_m else None,
                                    map=str(map_path), grid=str(grid_path)),
                            validate=check_mission(cache))
    nav = make_navigator("sim", scene=scene, grid=OccupancyGrid.load(grid_path), omap=omap)
    robot = Robot(nav, costmap=lambda: cache.costmap(mission))
    start = nav.current_pose()
    with stage("plan"):
        choice = cache.goal(mission, start)
        planned = plan(cache.costmap(mission), start, choice.pose)
    with stage("drive"):
        sched.run(mission_executor(robot, cache), until_idle=True, poll=0.05)
    done = sched.get(mission.id)
    sched.close()
    final = nav.current_pose()
    goal = robot.goal or done.goal or choice.pose  # the goal last driven to (it may be chosen again)
    dist = math.hypot(final.x - goal.x, final.y - goal.y)
    scene_target = next((sid for sid, name in truth_ids.items() if name == target), None)
    driven = np.array([[p.x, p.y] for p in nav.trajectory])
    with stage("report"):
        images = _write_images(out, omap, sweeps, OccupancyGrid.load(grid_path), session, planned, driven,
                               goal, final)
    timings = {**stage.seconds, "total": round(time.perf_counter() - t_all, 3)}
    transcript = session.transcript()
    summary = {
        "target": target, "scene_target": scene_target, "arrived": done.status.value == "succeeded",
        "mission": {"id": done.id, "status": done.status.value, "reason": done.reason,
                    "retried": list(robot.notes)},
        "distance_to_goal": round(dist, 3), "goal": [round(v, 3) for v in goal.as_list()],
        "final_pose": [round(v, 3) for v in final.as_list()], "start_pose": [round(v, 3) for v in start.as_list()],
        "planned_length": round(path_length(planned), 3), "driven_length": round(_length(driven), 3),
        "turns": len(said), "dialogue": [{"user": t["text"], "robot": t["reply"], "candidates": t["candidates"],
                                          "question": t.get("question")} for t in transcript["turns"]],
        "objects": len(omap.objects), "categories": omap.categories, "perception": notes,
        "warnings": len(omap.warnings), "space": space, "seed": seed, "timings": timings,
        "images": images,
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=1), encoding="utf-8")
    (out / "report.html").write_text(report_html(summary), encoding="utf-8")
    return summary


def _action(action: str | None) -> str:
    from ambinav.mission.model import ACTIONS

    return action if action in ACTIONS else "go_to"


def _length(xy: np.ndarray) -> float:
    return float(np.linalg.norm(np.diff(xy, axis=0), axis=1).sum()) if len(xy) >= 2 else 0.0


def _write_images(out: Path, omap, sweeps, grid, session, planned, driven, goal, robot) -> dict:
    """views/<sweep>_<i>.jpg (the target highlighted), map.png; returns their relative paths."""
    from ambinav.mapping.draw_map import draw_object_map
    from ambinav.web.draw import draw_route
    from ambinav.web.pipeline import mark_view

    (out / "views").mkdir(exist_ok=True)
    first = session.transcript()["turns"][0]["candidates"]
    views = []
    for sweep in sweeps:
        for view in sweep.views:
            img = mark_view(omap, sweep, view.index, {session.target}, shown=400)
            name = f"views/{sweep.id}_{view.index}.jpg"
            cv2.imwrite(str(out / name), cv2.cvtColor(img, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_JPEG_QUALITY, 85])
            shown = {o.id for o in omap.objects for r in o.views if r.sweep == sweep.id and r.view == view.index}
            views.append({"file": name, "sweep": sweep.id, "view": view.index,
                          "target": session.target in shown, "candidates": sorted(shown & set(first))})
    img = draw_route(draw_object_map(omap, grid), grid, planned, driven, goal, robot)
    cv2.imwrite(str(out / "map.png"), cv2.cvtColor(img, cv2.COLOR_RGB2BGR))
    return {"map": "map.png", "views": views}


def report_html(s: dict) -> str:
    """The self-contained report page (images are files beside it)."""
    e = html.escape
    ok = s["arrived"]
    rows = "".join(f"<tr><td>{e(k)}</td><td>{v:.2f} s</td></tr>" for k, v in s["timings"].items())
    chat = []
    for i, t in enumerate(s["dialogue"], 1):
        chat.append(f'<div class="msg user"><b>You</b> {e(t["user"])}</div>')
        cands = ", ".join(t["candidates"][:12]) + (" ..." if len(t["candidates"]) > 12 else "")
        chat.append(f'<div class="msg robot"><b>Robot</b> {e(t["robot"])}'
                    f'<div class="cands">turn {i}: {len(t["candidates"])} candidate(s): {e(cands)}</div></div>')
    views = "".join(
        f'<figure class="{"hit" if v["target"] else ""}"><a href="{e(v["file"])}"><img src="{e(v["file"])}" alt="view {v["view"]}"></a>'
        f'<figcaption>{e(v["sweep"])} view {v["view"]}{" — target" if v["target"] else ""}</figcaption></figure>'
        for v in s["images"]["views"])
    notes = "".join(f"<li>{e(n)}</li>" for n in s["perception"])
    status = (f'<span class="ok">arrived</span> {s["distance_to_goal"]:.2f} m from the goal' if ok else
              f'<span class="bad">{e(s["mission"]["status"])}</span>: {e(s["mission"]["reason"] or "")}')
    return f"""<!doctype html>
<html lang="en"><head><meta charset="utf-8"><meta name="viewport" content="width=device-width, initial-scale=1">
<title>ambinav demo — {e(s["space"])}</title>
<style>
body{{font:15px/1.45 system-ui,sans-serif;margin:0;background:#f4f5f7;color:#1d2330}}
header{{background:#1d2a3a;color:#fff;padding:14px 24px}} header h1{{margin:0;font-size:20px}}
main{{display:grid;grid-template-columns:minmax(320px,1fr) minmax(320px,1fr);gap:18px;padding:18px 24px}}
section{{background:#fff;border-radius:8px;padding:14px 18px;box-shadow:0 1px 3px #0002}}
h2{{font-size:16px;margin:0 0 10px}} .wide{{grid-column:1/-1}}
.msg{{padding:8px 12px;border-radius:8px;margin:6px 0;max-width:90%}} .user{{background:#dbeafe;margin-left:auto}}
.robot{{background:#eef0f3}} .cands{{color:#556;font-size:13px;margin-top:4px}}
.views{{display:grid;grid-template-columns:repeat(auto-fill,minmax(300px,1fr));gap:10px}}
figure{{margin:0}} figure img{{width:100%;border-radius:4px;border:3px solid transparent}}
figure.hit img{{border-color:#e6850e}} figcaption{{font-size:13px;color:#556}}
img.map{{max-width:100%;border-radius:4px}} table{{border-collapse:collapse}} td{{padding:2px 14px 2px 0}}
.ok{{color:#15803d;font-weight:600}} .bad{{color:#b91c1c;font-weight:600}} .legend span{{margin-right:14px}}
@media (max-width:800px){{main{{grid-template-columns:1fr}}}}
</style></head><body>
<header><h1>ambinav demo — {e(s["space"])}: go to {e(s["target"])}</h1>
<div>{status}; {s["turns"]} turns; {s["objects"]} objects mapped; {s["timings"]["total"]:.1f} s in all</div></header>
<main>
<section><h2>Dialogue</h2>{"".join(chat)}
<p>Mission {e(s["mission"]["id"])}: {e(s["mission"]["status"])} — {e(s["mission"]["reason"] or "")}</p>
{"".join(f'<p class="cands">{e(n)}</p>' for n in s["mission"].get("retried", []))}</section>
<section><h2>Map, planned and driven path</h2><img class="map" src="{e(s["images"]["map"])}" alt="map">
<div class="legend"><span style="color:#006ee6">- - planned ({s["planned_length"]:.2f} m)</span>
<span style="color:#14a03c">— driven ({s["driven_length"]:.2f} m)</span><span style="color:#e67800">○ goal</span>
<span style="color:#dc1e1e">● robot</span></div></section>
<section class="wide"><h2>Marked views (target {e(s["target"])} highlighted)</h2><div class="views">{views}</div></section>
<section><h2>Perception</h2><ul>{notes}</ul></section>
<section><h2>Timings</h2><table>{rows}</table></section>
</main></body></html>
"""
