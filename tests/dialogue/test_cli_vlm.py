"""`ambinav ground` and `ambinav chat` with the vlm and hybrid resolvers: --strategy, --detail, --sweeps."""

import json

import pytest
from typer.testing import CliRunner

from ambinav.cli import app, main

MISSION = json.dumps({"action": "go_to", "category": "chair", "time": None, "time_text": None,
                      "position": None, "destination": None, "quantity": 1})


def test_ground_with_vlm_grid_low(vlm_room, vlm_chat, tmp_path):
    objects, sweep = vlm_room
    script, model = vlm_chat
    script.replies.extend([MISSION, "The chair is labeled as chair2 in the first image."])
    q = tmp_path / "q.jsonl"
    q.write_text(json.dumps({"id": "a", "turns": ["Please go to the red chair."]}) + "\n")
    out = tmp_path / "r.jsonl"
    r = CliRunner().invoke(app, ["ground", "--map", str(objects), "--queries", str(q), "--out", str(out),
                                 "--resolver", f"vlm:{model}", "--strategy", "grid", "--detail", "low",
                                 "--sweeps", str(sweep)])
    assert r.exit_code == 0, r.output
    got = json.loads(out.read_text())
    assert got["target"] == "chair2" and got["turns"][0]["usage"]["strategy"] == "grid"
    parts = script.images(1)
    assert len(parts) == 1 and parts[0]["image_url"]["detail"] == "low"  # one composed grid image


def test_chat_with_hybrid_focused(vlm_room, vlm_chat, tmp_path):
    objects, sweep = vlm_room
    script, model = vlm_chat
    script.replies.append("The chair is labeled as chair1 in the first image.")
    save = tmp_path / "t.json"
    r = CliRunner().invoke(app, ["chat", "--map", str(objects), "--resolver", f"hybrid:{model}",
                                 "--strategy", "focused", "--detail", "auto", "--sweeps", str(sweep),
                                 "--save", str(save)], input="Go to the chair by the table\nquit\n")
    assert r.exit_code == 0, r.output
    t = json.loads(save.read_text())
    assert t["resolver"] == "hybrid" and t["target"] == "chair1"
    assert t["turns"][0]["usage"]["decided_by"] == "vlm"
    assert len(script.requests) == 1 and all(p["image_url"]["detail"] in ("low", "high")
                                             for p in script.images(0))  # auto picks per crop


def test_env_defaults_reach_the_resolver(vlm_room, vlm_chat, tmp_path, monkeypatch):
    objects, sweep = vlm_room
    script, model = vlm_chat
    monkeypatch.setenv("AMBINAV_VLM_STRATEGY", "strip")
    monkeypatch.setenv("AMBINAV_VLM_SWEEPS", str(sweep))
    script.replies.extend([MISSION, "The chair is labeled as chair3 in the fifth image."])
    q = tmp_path / "q.jsonl"
    q.write_text(json.dumps({"id": "a", "turns": ["Go to the blue chair."]}) + "\n")
    out = tmp_path / "r.jsonl"
    r = CliRunner().invoke(app, ["ground", "--map", str(objects), "--queries", str(q), "--out", str(out),
                                 "--resolver", f"vlm:{model}"])
    assert r.exit_code == 0, r.output
    assert json.loads(out.read_text())["turns"][0]["usage"]["strategy"] == "strip"


@pytest.mark.parametrize("args, says", [
    (["--strategy", "mosaic", "--resolver", "vlm:x"], "unknown strategy 'mosaic'"),
    (["--detail", "ultra", "--resolver", "vlm:x"], "unknown detail 'ultra'"),
    (["--strategy", "grid"], "only apply to the vlm and hybrid resolvers"),
    (["--resolver", "oracle"], "unknown resolver 'oracle'"),
])
def test_bad_resolver_options_are_one_line_errors(vlm_room, tmp_path, capsys, args, says):
    q = tmp_path / "q.jsonl"
    q.write_text('{"turns": ["go to the chair"]}\n')
    with pytest.raises(SystemExit) as e:
        main(["ground", "--map", str(vlm_room[0]), "--queries", str(q), "--out", str(tmp_path / "o"), *args])
    err = capsys.readouterr().err
    assert e.value.code == 2 and says in err and "Traceback" not in err
