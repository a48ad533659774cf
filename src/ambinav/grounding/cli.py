"""Commands of ambinav.grounding: batch grounding of dialogues and a terminal chat.

    ambinav ground --map out/objects.json --queries queries.jsonl --out results.jsonl
    ambinav chat --map out/objects.json --viewpoint 4,3.2,0 --save transcript.json
    ambinav chat --map out/objects.json --resolver hybrid:ollama:qwen2.5vl:7b --strategy focused \
        --detail auto --sweeps out/render

``--strategy``, ``--detail`` and ``--sweeps`` go to the vlm and hybrid resolvers (their defaults:
AMBINAV_VLM_STRATEGY, AMBINAV_VLM_DETAIL, the map's ``sweeps`` or AMBINAV_VLM_SWEEPS).
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

import typer

from ambinav.errors import AmbinavError, InputError, NotFoundError
from ambinav.language.lexicon import count


def register(app: typer.Typer) -> None:
    """Add this package's commands to the main app."""
    app.command("ground")(ground)
    app.command("chat")(chat)


def _pose(text: str | None, where: str):
    from ambinav.geometry.camera import Pose2D

    if text is None:
        return None
    try:
        vals = [float(v) for v in text.replace(" ", "").split(",")]
    except ValueError:
        raise InputError(f"{where}: expected x,y,yaw numbers, got {text!r}.") from None
    return Pose2D.parse(vals, where)


STRATEGIES = ("multi", "grid", "strip", "sequential", "focused")
DETAILS = ("low", "high", "auto")
_RESOLVER_HELP = "map, vlm:MODEL or hybrid:MODEL (e.g. vlm:openai:gpt-4o, hybrid:ollama:qwen2.5vl:7b)."
_STRATEGY_HELP = "vlm/hybrid image strategy: " + ", ".join(STRATEGIES) + "."
_DETAIL_HELP = "vlm/hybrid image detail: low, high or auto."
_SWEEPS_HELP = "vlm/hybrid: sweep directories (or folders of them) to show the model."


def resolver_factory(spec: str, strategy: str | None = None, detail: str | None = None,
                     sweeps: list[Path] | None = None):
    """A function making the resolver ``spec`` with the VLM options; bad values fail here, once."""
    from ambinav.dialogue.base import make_resolver

    name = spec.partition(":")[0]
    if strategy is not None and strategy not in STRATEGIES:
        raise InputError(f"--strategy: unknown strategy {strategy!r}; choose one of {', '.join(STRATEGIES)}.")
    if detail is not None and detail not in DETAILS:
        raise InputError(f"--detail: unknown detail {detail!r}; choose low, high or auto.")
    given = {k: v for k, v in (("strategy", strategy), ("detail", detail), ("sweeps", sweeps)) if v}
    if given and name not in ("vlm", "hybrid"):
        flags = ", ".join(f"--{k}" for k in given)
        raise InputError(f"{flags} only apply to the vlm and hybrid resolvers, not {spec!r}.")
    if "sweeps" in given:
        given["sweeps"] = [str(p) for p in given["sweeps"]]

    first = [make_resolver(spec, **given)]  # a bad resolver name or model string fails before any work

    def make():
        return first.pop() if first else make_resolver(spec, **given)

    return make


def ground(
    map_path: Path = typer.Option(None, "--map", help="objects.json (lines may name their own 'map')."),
    queries: Path = typer.Option(..., "--queries", help="Dialogue batch, one JSON object a line."),
    out: Path = typer.Option(..., "--out", help="Results, one JSON object a line."),
    resolver: str = typer.Option("map", "--resolver", help=_RESOLVER_HELP),
    strategy: str = typer.Option(None, "--strategy", help=_STRATEGY_HELP),
    detail: str = typer.Option(None, "--detail", help=_DETAIL_HELP),
    sweeps: list[Path] = typer.Option(None, "--sweeps", help=_SWEEPS_HELP),
) -> None:
    """Resolve every dialogue of a batch (DESIGN.md format); turns are cumulative.

    A bad line (not JSON, no list of turns, a missing map...) is reported on stderr and as an
    ``{"id", "error"}`` record in its place; the other lines are still resolved, and the
    command exits 1 at the end when any line failed.
    """
    from ambinav.mapping.objectmap import ObjectMap

    if not queries.is_file():
        raise NotFoundError(f"{queries}: no such queries file.")
    items = read_batch(queries)
    if not items:
        raise InputError(f"{queries}: no dialogues (the file has no non-empty lines).")
    default = ObjectMap.load(map_path) if map_path is not None else None
    make = resolver_factory(resolver, strategy, detail, sweeps)
    batch = _Batch(queries, default, make)
    out.parent.mkdir(parents=True, exist_ok=True)
    n_target = n_failed = 0
    with out.open("w", encoding="utf-8") as f:
        show = sys.stderr.isatty()  # a VLM batch takes minutes: say how far it got
        for k, (lineno, item, error) in enumerate(items, 1):
            if show:
                print(f"\r{k}/{len(items)} dialogues", end="", file=sys.stderr, flush=True)
            where = f"{queries}:{lineno}"
            record = None
            if error is None:
                try:
                    record = batch.resolve(item, where)
                except AmbinavError as e:
                    error = str(e)
            if record is None:
                n_failed += 1
                # a line-wide complaint already names the line; others (a map's) get it in front
                msg = error if error.startswith(where + ":") else f"{where}: {error}"
                print(("\r" if show else "") + f"error: {msg}", file=sys.stderr)
                record = {"id": item["id"], "error": msg}
            else:
                n_target += record["target"] is not None
            f.write(json.dumps(record) + "\n")
            f.flush()  # a long batch stopped half-way keeps the lines done
    failed = f", {n_failed} failed" if n_failed else ""
    print(("\r" if show else "") + f"{count(len(items), 'dialogue')}{failed}, {n_target} resolved to one "
          f"object -> {out}", file=sys.stderr)
    if n_failed:
        raise typer.Exit(1)


class _Batch:
    """The maps (loaded once each, failures remembered) and one resolver per map of a batch."""

    def __init__(self, queries: Path, default, make):
        self.queries, self.default, self.make = queries, default, make
        self.maps: dict[Path, object] = {}  # path -> ObjectMap, or the AmbinavError loading it
        self.per_map: dict[int, object] = {}  # one resolver per map: a VLM resolver keeps its map's views

    def omap(self, item: dict, where: str):
        from ambinav.mapping.objectmap import ObjectMap

        if item.get("map") is None:
            if self.default is None:
                raise InputError(f"{where}: no 'map' on the line and no --map given.")
            return self.default
        p = (self.queries.parent / str(item["map"])).resolve()
        if p not in self.maps:
            try:
                self.maps[p] = ObjectMap.load(p)
            except AmbinavError as e:
                self.maps[p] = e
        if isinstance(self.maps[p], AmbinavError):
            raise self.maps[p]
        return self.maps[p]

    def resolve(self, item: dict, where: str) -> dict:
        """The result record of one dialogue; AmbinavError for a bad map, viewpoint or turn."""
        from ambinav.dialogue.session import DialogueSession
        from ambinav.geometry.camera import Pose2D

        omap = self.omap(item, where)
        vp = Pose2D.parse(item["viewpoint"], f"{where}.viewpoint") if item.get("viewpoint") is not None else None
        if id(omap) not in self.per_map:
            self.per_map[id(omap)] = self.make()
        session = DialogueSession(omap, self.per_map[id(omap)], viewpoint=vp)
        turns = [session.turn(t).to_dict() for t in item["turns"]]
        return {"id": item["id"], "turns": turns, "target": session.target}


def read_batch(path: Path) -> list[tuple[int, dict, str | None]]:
    """(line number, item, error) for each non-empty line; ``error`` is one sentence naming the
    line when it is not a dialogue (the item then holds just its id, for the error record)."""
    items = []
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except UnicodeDecodeError:
        raise InputError(f"{path}: not UTF-8 text.") from None
    for i, line in enumerate(lines, 1):
        if not line.strip():
            continue
        error = None
        try:
            item = json.loads(line)
        except json.JSONDecodeError as e:
            item, error = {}, f"{path}:{i}: not valid JSON ({e.msg})."
        if error is None and (not isinstance(item, dict) or not isinstance(item.get("turns"), list)
                              or not all(isinstance(t, str) for t in item["turns"])):
            error = f"{path}:{i}: expected an object with 'turns', a list of strings."
        if not isinstance(item, dict):
            item = {}
        item = dict(item) if error is None else {"id": item.get("id")}
        item["id"] = f"line{i}" if item.get("id") is None else str(item["id"])
        items.append((i, item, error))
    return items


def _check_writable(path: Path, flag: str) -> None:
    """Fail now, not after a long chat, when ``path`` cannot be written (its folder is made)."""
    if path.is_dir():
        raise InputError(f"{flag}: {path} is a directory, not a file.")
    path.parent.mkdir(parents=True, exist_ok=True)  # a file on the way is the CLI's one-line error
    if not os.access(path.parent, os.W_OK) or (path.exists() and not os.access(path, os.W_OK)):
        raise InputError(f"{flag}: {path} cannot be written (permission denied).")


def chat(
    map_path: Path = typer.Option(..., "--map", help="objects.json"),
    viewpoint: str = typer.Option(None, "--viewpoint", help="x,y,yaw of the viewer (default: first snapshot point)."),
    save: Path = typer.Option(None, "--save", help="Write the transcript as JSON here at the end (also on Ctrl-C or Ctrl-D)."),
    resolver: str = typer.Option("map", "--resolver", help=_RESOLVER_HELP),
    strategy: str = typer.Option(None, "--strategy", help=_STRATEGY_HELP),
    detail: str = typer.Option(None, "--detail", help=_DETAIL_HELP),
    sweeps: list[Path] = typer.Option(None, "--sweeps", help=_SWEEPS_HELP),
    max_turns: int = typer.Option(None, "--max-turns", help="Give up after this many turns."),
    voice: bool = typer.Option(False, "--voice", help="Speak instead of typing (push-to-talk; see --wav)."),
    wav: list[Path] = typer.Option(None, "--wav", help="With --voice: recorded turns, in order, instead of the microphone."),
    stt: str = typer.Option("sphinx", "--stt", help="Speech to text: sphinx, sphinx-general, openai:whisper-1, URL#model."),
    tts: str = typer.Option("espeak", "--tts", help="The robot's voice with --voice: espeak[:VOICE], openai:tts-1 or none."),
) -> None:
    """Talk to the robot in the terminal: candidates, its question, and the mission once resolved.

    Type a choice's number to pick it, 'new' to start over, 'quit' (or Ctrl-D) to stop.
    With --voice every heard turn is shown (and can be corrected) before it is sent.
    """
    from rich.console import Console
    from rich.markup import escape

    from ambinav.dialogue.session import DialogueSession
    from ambinav.mapping.objectmap import ObjectMap

    console = Console(highlight=False)
    if save is not None:
        _check_writable(save, "--save")
    omap = ObjectMap.load(map_path)
    vp = _pose(viewpoint, "--viewpoint")
    make = resolver_factory(resolver, strategy, detail, sweeps)
    res = make()  # one resolver for the whole chat: a VLM resolver keeps its encoded views
    session = DialogueSession(omap, res, viewpoint=vp, max_turns=max_turns)
    transcripts = []
    console.print(f"[bold]{count(len(omap.objects), 'object')}[/bold] in {map_path}. Say what you want, e.g. "
                  "'Please go to the chair.' ('quit' to stop)")
    choices: list[dict] = []
    interrupted = False
    read, say = input, None
    if voice or wav:
        from ambinav.speech.voice import VoiceTurns

        turns = VoiceTurns(omap, stt=stt, wavs=wav, tts=tts, echo=lambda t: console.print(t, markup=False),
                           context=lambda: session.ctx)  # the recogniser expects answers to the last question
        read, say = turns.read, turns.say
    try:
        while True:
            try:
                text = read("you> ")
            except EOFError:
                break
            cmd = text.strip().lower()
            if cmd in ("quit", "exit", "bye", "q"):
                break
            if cmd in ("new", "reset", "start over"):
                transcripts.append(session.transcript())
                session = DialogueSession(omap, res, viewpoint=vp, max_turns=max_turns)
                choices = []
                console.print("[dim]New request.[/dim]")
                continue
            if cmd.isdigit() and choices and 1 <= int(cmd) <= len(choices):
                text = choices[int(cmd) - 1]["label"]
                console.print(f"[dim]you chose: {text}[/dim]")
            r = session.turn(text)
            choices = r.choices
            show = r.reply.replace(r.question, "").strip() if r.question else r.reply
            console.print(f"robot> {show}", markup=False)
            if r.failed and r.error:
                console.print(f"[red]failed:[/red] {escape(r.error)}")
            console.print(f"[cyan]{count(len(r.candidates), 'candidate')}:[/cyan] {', '.join(r.candidates[:20])}"
                          + (" ..." if len(r.candidates) > 20 else ""))
            if r.question:
                console.print(f"[yellow]robot asks:[/yellow] {r.question}")
                for i, c in enumerate(choices, 1):
                    console.print(f"  [{i}] {c['label']}")
            if say is not None:
                say(f"{show} {r.question or ''}")
            if session.target is not None and session.mission is not None:
                m = session.mission
                console.print(f"[green]mission:[/green] action={m.action} target={session.target} "
                              f"time={m.time or 'now'}" + (f" destination={m.destination}" if m.destination else ""))
            if session.done:
                console.print("[red]No turns left.[/red]")
                break
    except KeyboardInterrupt:  # Ctrl-C: keep what was said so far, then stop as interrupted
        console.print()
        interrupted = True
    finally:  # also when a turn fails (e.g. a VLM server drops the connection)
        transcripts.append(session.transcript())
        if save is not None:
            data = transcripts[0] if len(transcripts) == 1 else {"dialogues": transcripts}
            save.write_text(json.dumps(data, indent=1), encoding="utf-8")
            console.print(f"transcript -> {save}")
    if interrupted:
        raise typer.Exit(130)
