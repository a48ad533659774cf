"""Speech step accuracy: WER and unchanged dialogue targets, domain model vs. general model.

    .venv/bin/python benchmarks/speech_wer.py                       # ~120 turns, 4 voices, clean/20/10 dB
    .venv/bin/python benchmarks/speech_wer.py --limit 40 --snr clean --json
    .venv/bin/python benchmarks/speech_wer.py --corpus tests/grounding/heldout2/corpus.jsonl --snr clean

The turns come from the grounding corpus (tests/grounding/corpus, read-only here; the domain model
is built from the map and the parser's vocabulary, never from these dialogues; its phrase weights
were set while reading this corpus's errors, so the held-out corpora give the unbiased figure). Each dialogue is
spoken by espeak-ng in one of several voices and speeds, white noise is added at each SNR, and
every engine transcribes it. Reported per engine and SNR: word error rate (spoken-form
normalisation, speech.wer), the share of turns with no speech found, and the share of dialogues
whose resolved object (DialogueSession on the transcripts vs. on the typed text) is unchanged.
The general model runs on clean speech only unless --general-snr says otherwise (it is slow).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
VOICES = ["en-us", "en-us+f2", "en-us+klatt", "en-us+f4", "en-us+m1"]  # US English, as the acoustic model
SPEEDS = [150, 175, 130]


def load_jsonl(path: Path) -> list[dict]:
    """A held-out corpus file: one dialogue a line, ``map`` relative to the file, ``turns[].text``."""
    from ambinav.geometry.camera import Pose2D
    from ambinav.mapping.objectmap import ObjectMap

    maps: dict[str, ObjectMap] = {}
    out = []
    for line in path.read_text(encoding="utf-8").splitlines():
        if not line.strip():
            continue
        item = json.loads(line)
        if item["map"] not in maps:
            maps[item["map"]] = ObjectMap.load(path.parent / item["map"])
        omap = maps[item["map"]]
        vp = item.get("viewpoint")
        out.append({"file": item["map"], "map": omap, "turns": [(t["text"], None) for t in item["turns"]],
                    "viewpoint": Pose2D.parse(vp) if vp else omap.viewpoint()})
    return out


def dialogues(folder: Path, limit: int) -> list[dict]:
    """Corpus dialogues in English with spoken turns, spread over the files, up to ``limit`` turns.

    ``folder`` is a folder of corpus YAML files (ambinav.grounding.corpus) or a ``.jsonl`` file.
    """
    from ambinav.grounding.corpus import load_corpus
    from ambinav.language.vocab import is_mostly_foreign

    by_file: dict[str, list[dict]] = {}
    for d in (load_jsonl(folder) if folder.suffix == ".jsonl" else load_corpus(folder)):
        texts = [t for t, _ in d["turns"]]
        if all(t.strip() and t.isascii() and not is_mostly_foreign(t) for t in texts):
            by_file.setdefault(d["file"], []).append(d)
    out, turns, k = [], 0, 0
    files = sorted(by_file)
    while turns < limit and any(by_file.values()):  # round robin over the rooms
        f = files[k % len(files)]
        k += 1
        if by_file[f]:
            d = by_file[f].pop(0)
            out.append(d)
            turns += len(d["turns"])
    return out


def run(args) -> dict:
    from ambinav.dialogue.session import DialogueSession
    from ambinav.speech.audio import SpeechError, add_noise, decode_audio
    from ambinav.speech.service import engine
    from ambinav.speech.tts import espeak
    from ambinav.speech.wer import word_errors

    dlgs = dialogues(Path(args.corpus), args.limit)
    snrs = [None if s == "clean" else float(s) for s in args.snr.split(",")]
    engines = {"sphinx": snrs, "sphinx-general": [None if s == "clean" else float(s)
                                                  for s in args.general_snr.split(",")] if args.general_snr else []}
    # speak every turn once; the voice and speed rotate per dialogue
    t0 = time.perf_counter()
    for i, d in enumerate(dlgs):
        d["voice"], d["speed"] = VOICES[i % len(VOICES)] if not args.voices else args.voices.split(",")[i % len(args.voices.split(","))], SPEEDS[i % len(SPEEDS)]
        d["audio"] = [decode_audio(espeak(t, d["voice"], d["speed"])) for t, _ in d["turns"]]
        s = DialogueSession(d["map"], "map", viewpoint=d["viewpoint"])
        for t, _ in d["turns"]:
            s.turn(t)
        d["target"] = s.target
    n_turns = sum(len(d["turns"]) for d in dlgs)
    print(f"{len(dlgs)} dialogues, {n_turns} turns spoken in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    rows = []
    for name, conds in engines.items():
        for snr in conds:
            errs = words = missed = same = same_resolved = resolved = 0
            per_voice: dict[str, list[int]] = {}
            t1 = time.perf_counter()
            examples = []
            for di, d in enumerate(dlgs):
                stt = engine(name, d["map"])
                s = DialogueSession(d["map"], "map", viewpoint=d["viewpoint"])
                for ti, ((text, _), audio) in enumerate(zip(d["turns"], d["audio"], strict=True)):
                    if snr is not None:
                        audio = add_noise(audio, snr, seed=di * 100 + ti)
                    try:
                        tr = stt.transcribe(audio)
                        heard, raw = tr.text, tr.raw
                    except SpeechError:
                        heard = raw = ""
                        missed += 1
                    e, n = word_errors(text, raw)
                    errs, words = errs + e, words + n
                    pv = per_voice.setdefault(d["voice"], [0, 0])
                    pv[0] += e
                    pv[1] += n
                    if e and len(examples) < args.examples:
                        examples.append({"voice": d["voice"], "said": text, "heard": raw})
                    s.turn(heard)
                same += s.target == d["target"]
                if d["target"] is not None:
                    resolved += 1
                    same_resolved += s.target == d["target"]
            row = {"engine": name, "snr": "clean" if snr is None else f"{snr:g} dB",
                   "turns": n_turns, "dialogues": len(dlgs), "wer": round(errs / max(words, 1), 4),
                   "no_speech": round(missed / n_turns, 4),
                   "unchanged_targets": round(same / len(dlgs), 4),
                   "unchanged_resolved_targets": round(same_resolved / max(resolved, 1), 4),
                   "resolved_dialogues": resolved,
                   "wer_per_voice": {v: round(a / max(b, 1), 4) for v, (a, b) in per_voice.items()},
                   "seconds_per_turn": round((time.perf_counter() - t1) / n_turns, 3)}
            if args.examples:
                row["examples"] = examples
            rows.append(row)
            print(f"{name:15} {row['snr']:>6}  WER {row['wer']:.3f}  unchanged targets "
                  f"{row['unchanged_targets']:.3f} (resolved {row['unchanged_resolved_targets']:.3f})  "
                  f"no speech {row['no_speech']:.3f}  {row['seconds_per_turn']:.2f} s/turn", file=sys.stderr)
    return {"corpus": str(args.corpus), "voices": args.voices or ",".join(VOICES), "speeds": SPEEDS,
            "targets": {"wer_max": 0.15, "unchanged_min": 0.90, "condition": "sphinx, clean"}, "results": rows}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--corpus", default=str(ROOT / "tests" / "grounding" / "corpus"))
    ap.add_argument("--limit", type=int, default=120, help="at least this many turns (whole dialogues)")
    ap.add_argument("--snr", default="clean,20,10", help="comma list: clean and/or dB values")
    ap.add_argument("--general-snr", default="clean", help="SNRs for sphinx-general ('' to skip it)")
    ap.add_argument("--voices", default="", help=f"espeak-ng voices, default {','.join(VOICES)}")
    ap.add_argument("--examples", type=int, default=0, help="keep this many misrecognised turns per row")
    ap.add_argument("--json", action="store_true", help="print the report as JSON on stdout")
    args = ap.parse_args()
    report = run(args)
    if args.json:
        print(json.dumps(report, indent=1))
    else:
        for r in report["results"]:
            print(f"{r['engine']:15} {r['snr']:>6}  WER {r['wer']:.3f}  unchanged {r['unchanged_targets']:.3f}  "
                  f"per voice {r['wer_per_voice']}")


if __name__ == "__main__":
    main()
