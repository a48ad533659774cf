"""Full VisDia-Sim figures: generate (once), then run the standard configurations and time them.

    .venv/bin/python benchmarks/visdia.py --data /tmp/visdia-sim --out /tmp/visdia-runs [--json]

Runs, on the standard dataset (65 items in five spaces):
  map resolver + sim perception, fixed dialogues      (target: T >= 0.90 in every space)
  map resolver + sim perception, interactive mode      (target: cafeteria mean turns <= 2)
  map resolver + ssd perception (depth segmenter), fixed dialogues (reported honestly beside)
  map resolver + sim perception with the paper's projection (Eq. 1), fixed dialogues
Rendering is timed separately from the runs (target: a full run <= 5 minutes, rendering excluded).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from ambinav.bench.generate import generate_dataset
from ambinav.bench.runner import RunConfig, run_benchmark

CONFIGS = {
    "map-sim": RunConfig("map", "sim"),
    "map-sim-interactive": RunConfig("map", "sim", mode="interactive"),
    "map-ssd": RunConfig("map", "ssd"),
    "map-sim-paper": RunConfig("map", "sim", projection="paper"),
}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", type=Path, default=Path("/tmp/visdia-sim"), help="dataset folder (generated if missing)")
    ap.add_argument("--out", type=Path, default=Path("/tmp/visdia-runs"), help="folder for the runs")
    ap.add_argument("--scale", type=int, default=1)
    ap.add_argument("--configs", default=",".join(CONFIGS), help="comma-separated: " + ", ".join(CONFIGS))
    ap.add_argument("--fresh", action="store_true", help="ignore cached maps and item results")
    ap.add_argument("--json", action="store_true", help="print the figures as JSON")
    args = ap.parse_args(argv)

    figures: dict = {"configs": {}}
    t0 = time.perf_counter()
    if not (args.data / "dataset.json").is_file():
        generate_dataset(args.data, args.scale,
                         progress=lambda stem, done, total: print(f"rendering {stem}: {done}/{total}", file=sys.stderr))
    figures["generate_seconds"] = round(time.perf_counter() - t0, 1)
    for name in args.configs.split(","):
        cfg = CONFIGS[name]
        out = args.out / name
        if args.fresh and out.exists():
            import shutil

            shutil.rmtree(out)
        t = time.perf_counter()
        report = run_benchmark(args.data, out, cfg)
        entry = {"seconds": round(time.perf_counter() - t, 1), "spaces": report["spaces"],
                 "level1": {k: {m: v[m] for m in ("mean", "std", "min", "max", "found_share")}
                            for k, v in report["level1"].items()},
                 "errors": report["errors"]}
        if "interactive" in report:
            entry["interactive"] = report["interactive"]
        figures["configs"][name] = entry
    if args.json:
        print(json.dumps(figures, indent=1))
        return 0
    print(f"dataset ready in {figures['generate_seconds']} s (rendering, once)")
    for name, e in figures["configs"].items():
        print(f"\n{name}: {e['seconds']} s")
        print(f"  {'space':16s} {'type':4s} {'n':>3s} {'SR/AR':>6s} {'AS/NS':>6s} {'T':>6s}")
        for sp, s in e["spaces"].items():
            a, b = s.get("SR", s.get("AR")), s.get("AS", s.get("NS"))
            print(f"  {sp:16s} {s['type']:4s} {s['n']:3d} {a:6.3f} {b:6.3f} {s['T']:6.3f}")
        for sp, s in e["level1"].items():
            if s["mean"] is not None:
                print(f"  level-1 {sp:16s} mean {s['mean']:.3f} std {s['std']:.3f} min {s['min']:.3f} "
                      f"max {s['max']:.3f} m, found {s['found_share']:.0%}")
        for sp, s in e.get("interactive", {}).items():
            print(f"  interactive {sp:16s} success {s['success_rate']:.2f} mean turns {s['mean_turns']} "
                  f"(fixed: success {s['fixed_success_rate']:.2f}, turns {s['fixed_mean_turns']})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
