"""Commands of ambinav.speech: transcribe a recorded turn with the map's domain model; speak a text.

    ambinav transcribe turn.wav --map out/objects.json
    ambinav transcribe turn.wav --map out/objects.json --stt sphinx-general --json
    ambinav say "Which chair do you mean?" --tts espeak:en-gb --out reply.wav
"""

from __future__ import annotations

import json
from pathlib import Path

import typer

from ambinav.errors import InputError, NotFoundError

STT_HELP = "sphinx (domain model, offline), sphinx-general, openai:whisper-1, URL#model, faster-whisper:PATH."


def register(app: typer.Typer) -> None:
    """Add this package's commands to the main app."""
    app.command("transcribe")(transcribe)
    app.command("say")(say)


def transcribe(
    files: list[Path] = typer.Argument(..., help="WAV/FLAC/OGG recordings (any rate, mono or stereo)."),
    map_path: Path = typer.Option(None, "--map", help="objects.json whose words the domain model knows."),
    stt: str = typer.Option("sphinx", "--stt", help=STT_HELP),
    as_json: bool = typer.Option(False, "--json", help="One JSON object a file instead of the text."),
) -> None:
    """Print what was said in each recording, as the dialogue would read it."""
    from ambinav.mapping.objectmap import ObjectMap
    from ambinav.speech.service import engine, transcribe_for_dialogue

    # the cheap checks first (backend name, files), before a map is read or a model loaded
    engine(stt)  # an unknown --stt is an InputError here
    for f in files:
        if not f.is_file():
            raise NotFoundError(f"{f}: no such audio file.")
    omap = ObjectMap.load(map_path) if map_path is not None else None
    failed = 0
    for f in files:
        out = transcribe_for_dialogue(f.read_bytes(), omap, stt, str(f))
        failed += not out["ok"]
        if not out["ok"] and len(files) == 1 and not as_json:
            raise InputError(out["message"])
        if as_json:
            print(json.dumps({"file": str(f), **out}))
        elif out["ok"]:
            print(out["text"] if len(files) == 1 else f"{f}: {out['text']}")
        else:
            print(f"{f}: {out['message']}")
    if failed == len(files):
        raise InputError(f"no speech recognised in {'the recording' if len(files) == 1 else 'any recording'}.")


def say(
    text: str = typer.Argument(..., help="What the robot says."),
    tts: str = typer.Option("espeak", "--tts", help="espeak[:VOICE], openai:tts-1, URL#model or none."),
    out: Path = typer.Option(None, "--out", help="Also write the WAV here."),
) -> None:
    """Speak a text the way the robot answers (plays it when a sound device exists)."""
    from ambinav.speech.tts import speak

    wav = speak(text, tts, save=out)
    if out is not None:
        print(f"{len(wav)} bytes -> {out}")
