"""``ambinav bench tokens``: image and text tokens the VLM strategies would spend on a dataset.

    ambinav bench tokens visdia-sim/dataset.json --json

Registered on the bench sub-app by ambinav.bench.cli through ``register_bench``.
"""

from __future__ import annotations

import json
from pathlib import Path

import typer


def tokens_cmd(
    dataset: Path = typer.Argument(..., help="dataset.json (or its folder)."),
    as_json: bool = typer.Option(False, "--json", help="Print the figures as JSON."),
    cache: Path | None = typer.Option(None, "--cache", help="Folder for the object maps built on the way "
                                      "(default: a folder in the system's temp directory)."),
    strategy: list[str] = typer.Option(None, "--strategy", help="Strategies to compare (repeatable; default "
                                       "multi and focused): multi, grid, strip, sequential, focused."),
) -> None:
    """Build the real request payloads of every dialogue under multi (high detail) and focused,
    count their tokens by the GPT-4o rule, and print the totals and their ratio."""
    from rich.console import Console

    from ambinav.errors import InputError
    from ambinav.vlm.bench_tokens import token_report
    from ambinav.vlm.views import STRATEGIES

    plan = None
    if strategy:
        bad = [s for s in strategy if s not in STRATEGIES]
        if bad:
            raise InputError(f"unknown strategy {bad[0]!r}; choose from {', '.join(STRATEGIES)}.")
        plan = {s: "auto" if s == "focused" else "high" for s in dict.fromkeys(strategy)}
    console = Console(stderr=True)
    with console.status("replaying dialogues") as status:
        report = token_report(dataset, cache=cache, strategies=plan, progress=lambda m: status.update(m))
    if as_json:
        print(json.dumps(report, indent=1))
        return
    print(f"{report['dialogues']} dialogues of {report['dataset']} (text tokens: {report['tokenizer']})")
    print(f"{'strategy':10s} {'image tokens':>13s} {'per dialogue':>13s} {'text/dialogue':>14s} "
          f"{'requests':>9s} {'target shown':>13s}")
    for name, s in report["strategies"].items():
        shown = "-" if s["target_shown"] is None else f"{100 * s['target_shown']:.1f} %"
        print(f"{name:10s} {s['image_tokens']:13d} {s['per_dialogue']:13.1f} {s['text_per_dialogue']:14.1f} "
              f"{s['requests']:9d} {shown:>13s}")
    if "ratio" in report:
        print(f"ratio multi / focused: {report['ratio']:.2f}")


def register_bench(bench_app: typer.Typer) -> None:
    """Add ``tokens`` to the ``ambinav bench`` sub-app."""
    bench_app.command("tokens")(tokens_cmd)
