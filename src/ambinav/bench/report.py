"""report.json, report.md and the plots of a benchmark run.

    write_report(report, "runs/map-sim")   # report.json, report.md, scores.png, level1_errors.png

The bar chart puts each space's T beside the paper's GPT-4o T (Table I; the classroom and
cafeteria rows of the paper are per case, drawn as their mean with the range).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ambinav.bench.metrics import PAPER_ROWS, PAPER_TABLE1, PAPER_TABLE2


def paper_t(space: str) -> tuple[float, float, float] | None:
    """(mean, min, max) of the paper's T over its rows for a space, or None."""
    rows = PAPER_ROWS.get(space)
    if not rows:
        return None
    ts = [PAPER_TABLE1[r][2] for r in rows]
    return float(np.mean(ts)), min(ts), max(ts)


def write_report(report: dict, out: str | Path) -> list[Path]:
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / "report.json", out / "report.md"]
    paths[0].write_text(json.dumps(report, indent=1), encoding="utf-8")
    paths[1].write_text(markdown(report), encoding="utf-8")
    paths += plot_scores(report, out / "scores.png")
    paths += plot_level1(report, out / "level1_errors.png")
    return paths


def _f(v, digits: int = 3) -> str:
    return "-" if v is None else f"{v:.{digits}f}"


def markdown(report: dict) -> str:
    cfg = report["config"]
    lines = [f"# VisDia run: {report['dataset']}", "",
             f"resolver `{cfg['resolver']}`, detector `{cfg['detector']}`, segmenter `{cfg['segmenter']}`, "
             f"projection `{cfg['projection']}`, mode `{cfg['mode']}`", "",
             "| space | type | n | SR / AR | AS / NS | T | paper T (GPT-4o) | mean turns |",
             "|---|---|---|---|---|---|---|---|"]
    for name, s in report["spaces"].items():
        first = s.get("SR", s.get("AR"))
        second = s.get("AS", s.get("NS"))
        p = paper_t(name)
        ptxt = "-" if p is None else (_f(p[0]) if p[1] == p[2] else f"{_f(p[0])} ({_f(p[1])}-{_f(p[2])})")
        lines.append(f"| {name} | {s['type']} | {s['n']} | {_f(first)} | {_f(second)} | {_f(s['T'])} | "
                     f"{ptxt} | {_f(s.get('turns'), 2)} |")
    pts = [(n, pid, p) for n, s in report["spaces"].items() for pid, p in (s.get("points") or {}).items()]
    if pts:
        lines += ["", "By snapshot point: " + "; ".join(f"{n} {pid} T {_f(p['T'])} (n {p['n']})"
                                                       for n, pid, p in pts) + "."]
    na = {n: s for n, s in report["spaces"].items() if s.get("not_computable")}
    if na:
        lines += ["", "Items whose turns carry counts but no ids (published VisDia type B) have no "
                  "AR, NS or T; their mean |count error| per turn: "
                  + ", ".join(f"{n} {_f(s.get('count_error'), 2)}" for n, s in na.items()) + "."]
    if report.get("relations"):
        lines += ["", "## Turns by what they said (right = exactly the true set, first miss counted)", "",
                  "| said | turns | right | share |", "|---|---|---|---|"]
        for kind, r in report["relations"].items():
            lines.append(f"| {kind} | {r['turns']} | {r['right']} | {r['right'] / r['turns']:.0%} |")
    if report.get("level1"):
        lines += ["", "## Level-1 error (m, objects the robot could see)", "",
                  "| space | mean | std | min | max | found | false objects | paper mean / max |",
                  "|---|---|---|---|---|---|---|---|"]
        for name, s in report["level1"].items():
            p = PAPER_TABLE2.get(name)
            share = "-" if s["found_share"] is None else f"{s['found']}/{s['n']} ({s['found_share']:.0%})"
            lines.append(f"| {name} | {_f(s['mean'])} | {_f(s['std'])} | {_f(s['min'])} | {_f(s['max'])} | "
                         f"{share} | {s.get('false_objects', 0)} | {'-' if p is None else f'{p[0]} / {p[3]}'} |")
    if report.get("interactive"):
        lines += ["", "## Interactive (simulated user answers the robot's questions)", "",
                  "| space | n | success | mean turns | fixed success | fixed mean turns |",
                  "|---|---|---|---|---|---|"]
        for name, s in report["interactive"].items():
            lines.append(f"| {name} | {s['n']} | {_f(s['success_rate'])} | {_f(s['mean_turns'], 2)} | "
                         f"{_f(s['fixed_success_rate'])} | {_f(s['fixed_mean_turns'], 2)} |")
    if report.get("errors"):
        lines += ["", f"{report['errors']} item(s) could not be played; see `error` in report.json."]
    t = report.get("timing")
    if t:
        lines += ["", f"Run time {t['seconds']} s (object maps {t['mapping_seconds']} s)."]
    return "\n".join(lines) + "\n"


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_scores(report: dict, path: Path) -> list[Path]:
    """Bars of T per space, ours beside the paper's GPT-4o (range as an error bar)."""
    names = list(report["spaces"])
    if not names:
        return []
    plt = _pyplot()
    ours = [report["spaces"][n]["T"] or 0.0 for n in names]
    paper = [paper_t(n) for n in names]
    x = np.arange(len(names))
    fig, ax = plt.subplots(figsize=(1.6 * len(names) + 2, 3.6), dpi=110)
    ax.bar(x - 0.2, ours, 0.4, label=f"ambinav ({report['config']['resolver']}, {report['config']['detector']})",
           color="#2a7ab0")
    pm = [p[0] if p else 0.0 for p in paper]
    ax.bar(x + 0.2, pm, 0.4, label="paper, GPT-4o (Table I)", color="#c9a227")
    ranged = [i for i, p in enumerate(paper) if p and p[2] > p[1]]  # spaces the paper gave per case
    if ranged:
        ax.errorbar(x[ranged] + 0.2, [pm[i] for i in ranged],
                    yerr=np.array([[paper[i][0] - paper[i][1], paper[i][2] - paper[i][0]] for i in ranged]).T,
                    fmt="none", ecolor="black", capsize=3, lw=1)
    ax.set_xticks(x, [f"{n}\n(type {report['spaces'][n]['type']})" for n in names], fontsize=8)
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("T_A / T_B")
    ax.axhline(0.9, color="gray", lw=0.8, ls="--")
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return [path]


def plot_level1(report: dict, path: Path) -> list[Path]:
    """Distribution of Level-1 centre errors per space."""
    data = {n: s["errors"] for n, s in report.get("level1", {}).items() if s.get("errors")}
    if not data:
        return []
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(1.5 * len(data) + 2, 3.4), dpi=110)
    ax.boxplot(list(data.values()), showmeans=True)
    ax.set_xticks(np.arange(1, len(data) + 1), list(data), fontsize=8)
    ax.set_ylabel("centre error (m)")
    ax.set_title("Level-1 error per object", fontsize=9)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return [path]
