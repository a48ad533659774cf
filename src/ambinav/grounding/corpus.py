"""Score a resolver on a hand-written corpus of dialogues over object maps.

    python benchmarks/grounding_corpus.py tests/grounding/corpus
    score_corpus(Path("tests/grounding/corpus"))["target_accuracy"]

A corpus is a folder of ``*.yaml`` files, each naming its map (relative to the file) and
listing dialogues; a dialogue is a list of turns ``"what the user says => expected ids"``,
where ``@category`` stands for every object of that category and ``-id`` removes one.
"""

from __future__ import annotations

from pathlib import Path

import yaml

from ambinav.dialogue.session import DialogueSession
from ambinav.errors import InputError
from ambinav.geometry.camera import Pose2D
from ambinav.language.lexicon import natural_sorted
from ambinav.mapping.objectmap import ObjectMap


def expand(spec: str, omap: ObjectMap, where: str) -> list[str]:
    ids: list[str] = []
    for tok in spec.split():
        if tok.startswith("@"):
            cat = tok[1:].replace("_", " ")
            found = [o.id for o in omap.objects if o.category == cat]
            if not found:
                raise InputError(f"{where}: no objects of category {cat!r} in the map.")
            ids += found
        elif tok.startswith("-"):
            ids = [i for i in ids if i != tok[1:]]
        elif tok == "none":
            continue
        else:
            if tok not in omap.by_id:
                raise InputError(f"{where}: unknown id {tok!r}.")
            ids.append(tok)
    return natural_sorted(set(ids))


def load_corpus(folder: Path) -> list[dict]:
    """Dialogues as dicts: file, map, viewpoint, turns [(text, expected ids)]."""
    out = []
    for f in sorted(Path(folder).glob("*.yaml")):
        doc = yaml.safe_load(f.read_text(encoding="utf-8"))
        omap = ObjectMap.load(f.parent / doc["map"])
        vp = doc.get("viewpoint")
        viewpoint = omap.viewpoint(vp) if isinstance(vp, str) else (Pose2D.parse(vp) if vp else omap.viewpoint())
        for k, dlg in enumerate(doc["dialogues"]):
            turns = []
            for j, t in enumerate(dlg):
                where = f"{f.name}: dialogue {k + 1}, turn {j + 1}"
                text, sep, spec = str(t).rpartition("=>")
                if not sep:
                    raise InputError(f"{where}: expected 'text => ids'.")
                turns.append((text.strip(), expand(spec, omap, where)))
            out.append({"file": f.name, "index": k + 1, "map": omap, "viewpoint": viewpoint, "turns": turns})
    return out


def score_corpus(folder: Path, resolver: str = "map", verbose: bool = False) -> dict:
    """Turn-set accuracy and target accuracy over the corpus; failures listed for reading."""
    dialogues = load_corpus(folder)
    n_turns = ok_turns = n_targets = ok_targets = 0
    failures = []
    for d in dialogues:
        s = DialogueSession(d["map"], resolver, viewpoint=d["viewpoint"])
        for text, want in d["turns"]:
            got = s.turn(text).candidates
            n_turns += 1
            if natural_sorted(got) == want:
                ok_turns += 1
            else:
                failures.append({"file": d["file"], "dialogue": d["index"], "text": text,
                                 "want": want, "got": natural_sorted(got)})
        final = d["turns"][-1][1]
        if len(final) == 1:
            n_targets += 1
            ok_targets += s.target == final[0]
    return {"dialogues": len(dialogues), "turns": n_turns, "turn_accuracy": ok_turns / max(n_turns, 1),
            "targets": n_targets, "target_accuracy": ok_targets / max(n_targets, 1), "failures": failures}
