"""Commands of ambinav.bench: ``ambinav bench generate | run | import-visdia`` (and ``tokens``, from vlm).

    ambinav bench generate --out visdia-sim
    ambinav bench run visdia-sim/dataset.json --resolver map --out runs/map-sim
"""

from __future__ import annotations

import importlib
import importlib.util
from pathlib import Path

import typer

bench_app = typer.Typer(no_args_is_help=True, help="The VisDia benchmark: dataset, runs, reports.")


@bench_app.command("generate")
def generate_cmd(
    out: Path = typer.Option(..., "--out", help="Folder for dataset.json, scenes/ and render/."),
    scale: int = typer.Option(1, "--scale", help="N times more items, from scenes of other seeds."),
    width: int = typer.Option(640, help="Rendered image width (px)."),
    height: int = typer.Option(480, help="Rendered image height (px)."),
) -> None:
    """Generate the VisDia-Sim dataset: scenes, rendered sweeps and maps, dialogue items."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from ambinav.bench.generate import generate_dataset

    with Progress(TextColumn("rendering {task.description}"), BarColumn(), MofNCompleteColumn(),
                  TimeElapsedColumn()) as bar:
        tasks: dict[str, int] = {}

        def progress(stem: str, done: int, total: int) -> None:
            if stem not in tasks:
                tasks[stem] = bar.add_task(stem, total=total)
            bar.update(tasks[stem], completed=done)

        ds = generate_dataset(out, scale, width=width, height=height, progress=progress)
    kinds = {}
    for it in ds.items:
        kinds.setdefault((it.space, it.type), 0)
        kinds[(it.space, it.type)] += 1
    for (space, kind), n in kinds.items():
        print(f"{space:16s} type {kind}: {n} items")
    print(f"wrote {out / 'dataset.json'}")


@bench_app.command("run")
def run_cmd(
    dataset: Path = typer.Argument(..., help="dataset.json (or its folder)."),
    out: Path = typer.Option(..., "--out", help="Folder for report.json, report.md, plots and caches."),
    resolver: str = typer.Option("map", help="map, vlm[:MODEL] or hybrid[:MODEL]."),
    detector: str = typer.Option("sim", help="Level-1 detector: sim or ssd (or yolo:PATH)."),
    segmenter: str | None = typer.Option(None, help="Level-1 segmenter (default: sim for sim, else depth)."),
    projection: str = typer.Option("pinhole", help="pinhole or paper (Eq. 1)."),
    mode: str = typer.Option("fixed", help="fixed dialogues, or interactive with the simulated user."),
    max_turns: int = typer.Option(8, help="Interactive mode: give up after this many turns."),
    lambda_sr: float = typer.Option(0.8, help="Weight of SR in T_A."),
    lambda_as: float = typer.Option(0.2, help="Weight of AS in T_A."),
    lambda_ar: float = typer.Option(0.6, help="Weight of AR in T_B."),
    lambda_ns: float = typer.Option(0.4, help="Weight of NS in T_B."),
) -> None:
    """Play the dataset through Level-1 and a resolver; write the metrics per space."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from ambinav.bench.runner import RunConfig, run_benchmark

    cfg = RunConfig(resolver, detector, segmenter, projection, mode, max_turns,
                    {"lambda_sr": lambda_sr, "lambda_as": lambda_as, "lambda_ar": lambda_ar, "lambda_ns": lambda_ns})
    with Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                  TimeElapsedColumn(), transient=True) as bar:
        task = bar.add_task("items", total=None)

        def progress(item_id: str, n: int, total: int) -> None:
            bar.update(task, completed=n, total=total, description=item_id or "report")

        run_benchmark(dataset, out, cfg, progress=progress)
    print((out / "report.md").read_text(encoding="utf-8"))


@bench_app.command("import-visdia")
def import_cmd(
    src: Path = typer.Argument(..., help="A space folder of the published VisDia data, or a folder of them."),
    out: Path = typer.Option(..., "--out", help="dataset.json to write (or its folder)."),
) -> None:
    """Turn the published VisDia layout into our dataset format."""
    from ambinav.bench.visdia_import import import_visdia

    ds = import_visdia(src, out)
    for w in ds.extra.get("warnings", []):
        print(f"warning: {w}")
    print(f"{len(ds.items)} items from {len(ds.spaces())} space(s) -> {ds.root / 'dataset.json'}")


def _add_vlm_commands() -> None:
    if importlib.util.find_spec("ambinav.vlm.cli") is None:
        return
    mod = importlib.import_module("ambinav.vlm.cli")
    if hasattr(mod, "register_bench"):
        mod.register_bench(bench_app)


_add_vlm_commands()


def register(app: typer.Typer) -> None:
    """Add ``ambinav bench ...`` to the main app."""
    app.add_typer(bench_app, name="bench")
