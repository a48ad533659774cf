"""Dialogue sessions across turns, the simulated user, and the ground/chat commands."""

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from ambinav.cli import app
from ambinav.dialogue.base import make_resolver
from ambinav.dialogue.session import DialogueSession
from ambinav.dialogue.simuser import SimulatedUser
from ambinav.mapping.objectmap import ObjectMap

CORPUS = Path(__file__).parents[1] / "grounding" / "corpus"


@pytest.fixture(scope="module")
def rooms():
    return {p.stem: ObjectMap.load(p) for p in CORPUS.glob("*.json")}


def test_paper_type_b_dialogue(rooms):
    s = DialogueSession(rooms["meeting-room-2"], max_turns=3)
    assert len(s.turn("Please go to the chair.").candidates) == 10
    assert s.turn("Hmm, I mean a high chair.").candidates == ["s7", "s10"]
    res = s.turn("I think the high chair I need is left of the door and closest to it.")
    assert s.target == "s7" and res.question is None and "Mission: go to s7 now." in res.reply
    assert s.done and s.turn("one more").failed
    t = s.transcript()
    assert t["target"] == "s7" and len(t["turns"]) == 3 and t["mission"]["target"] == "s7"


def test_map_resolver_is_registered():
    assert make_resolver("map").name == "map"


@pytest.mark.parametrize("space", ["meeting-room-1", "office", "meeting-room-2", "classroom", "cafeteria"])
def test_simulated_user_reaches_every_chair(rooms, space):
    omap = rooms[space]
    chairs = [o.id for o in omap.objects if o.category.endswith("chair")]
    reached = 0
    for target in chairs:
        s = DialogueSession(omap, max_turns=6)
        user = SimulatedUser(omap, target)
        res = s.turn("Please go to the chair.")
        while s.target is None and not s.done:
            res = s.turn(user.answer(res))
        reached += s.target == target
    assert reached / len(chairs) >= 0.9


def test_simulated_user_corrects_a_wrong_target(rooms):
    omap = rooms["meeting-room-1"]
    s = DialogueSession(omap)
    res = s.turn("Go to the white chair")
    assert s.target == "c9"
    answer = SimulatedUser(omap, "c10").answer(res)
    assert answer.startswith("No")
    s.turn(answer)
    assert s.target == "c10"


def test_ground_command(tmp_path):
    q = tmp_path / "q.jsonl"
    lines = [{"id": "q1", "turns": ["Please go to the chair.", "Hmm, I mean a high chair.",
                                    "The one by the door."]},
             {"id": "q2", "map": "rooms/office.json", "turns": ["Go to the blue office chair"],
              "viewpoint": [0.8, 0.8, 0.0]}]
    (tmp_path / "rooms").mkdir()
    (tmp_path / "rooms" / "office.json").write_text((CORPUS / "office.json").read_text())
    q.write_text("\n".join(json.dumps(x) for x in lines) + "\n\n")
    out = tmp_path / "r.jsonl"
    r = CliRunner().invoke(app, ["ground", "--map", str(CORPUS / "meeting-room-1.json"), "--queries", str(q),
                                 "--out", str(out)])
    assert r.exit_code == 0, r.output
    got = [json.loads(x) for x in out.read_text().splitlines()]
    assert got[0]["target"] == "c9" and got[0]["turns"][1]["candidates"] == ["c8", "c9"]
    assert "question" in got[0]["turns"][0] and got[1]["target"] == "oc3"


def test_ground_command_bad_lines_do_not_stop_the_batch(tmp_path, capsys):
    q = tmp_path / "q.jsonl"
    q.write_text('{"id": "a", "turns": ["Please go to the chair."]}\n{not json\n'
                 '{"id": "b", "turns": "text"}\n{"id": "c", "map": "nowhere.json", "turns": ["go"]}\n'
                 '\n{"id": "d", "turns": ["the sofa"]}\n')
    out = tmp_path / "r.jsonl"
    from ambinav.cli import main
    with pytest.raises(SystemExit) as e:
        main(["ground", "--map", str(CORPUS / "flat.json"), "--queries", str(q), "--out", str(out)])
    assert e.value.code == 1
    got = [json.loads(x) for x in out.read_text().splitlines()]
    assert [g["id"] for g in got] == ["a", "line2", "b", "c", "d"]
    assert "turns" in got[0] and "turns" in got[4] and "error" not in got[4]
    assert got[1]["error"] == f"{q}:2: not valid JSON (Expecting property name enclosed in double quotes)."
    assert got[2]["error"] == f"{q}:3: expected an object with 'turns', a list of strings."
    assert got[3]["error"].startswith(f"{q}:4: ") and "nowhere.json: no such object map file." in got[3]["error"]
    err = capsys.readouterr().err.splitlines()
    assert [x for x in err if x.startswith("error: ")] == [f"error: {g['error']}" for g in got[1:4]]
    assert err[-1].startswith("5 dialogues, 3 failed, ")


def test_ground_command_empty_queries(tmp_path, capsys):
    q = tmp_path / "q.jsonl"
    q.write_text("\n  \n")
    from ambinav.cli import main
    with pytest.raises(SystemExit) as e:
        main(["ground", "--map", str(CORPUS / "flat.json"), "--queries", str(q), "--out", str(tmp_path / "o")])
    assert e.value.code == 2
    assert capsys.readouterr().err == f"error: {q}: no dialogues (the file has no non-empty lines).\n"
    assert not (tmp_path / "o").exists()


def test_chat_command(tmp_path):
    save = tmp_path / "t.json"
    r = CliRunner().invoke(app, ["chat", "--map", str(CORPUS / "meeting-room-1.json"), "--save", str(save)],
                           input="Please go to the chair.\nthe high one\n1\nquit\n")
    assert r.exit_code == 0, r.output
    assert "robot asks:" in r.output and "mission:" in r.output
    t = json.loads(save.read_text())
    assert len(t["turns"]) == 3 and t["target"] in ("c8", "c9")


def test_chat_saves_on_end_of_input(tmp_path):
    save = tmp_path / "t.json"
    r = CliRunner().invoke(app, ["chat", "--map", str(CORPUS / "meeting-room-1.json"), "--save", str(save)],
                           input="Please go to the chair.\n")
    assert r.exit_code == 0, r.output
    assert [t["text"] for t in json.loads(save.read_text())["turns"]] == ["Please go to the chair."]


def _read_until(proc, text: str, timeout: float = 60.0) -> str:
    """The subprocess's stdout until ``text`` shows up (or it ends, or time runs out)."""
    import os
    import select
    import time

    got, end = b"", time.monotonic() + timeout
    while text.encode() not in got and time.monotonic() < end:
        ready, _, _ = select.select([proc.stdout], [], [], 0.5)
        if ready:
            chunk = os.read(proc.stdout.fileno(), 4096)
            if not chunk:
                break
            got += chunk
    return got.decode()


def test_chat_saves_on_ctrl_c(tmp_path):
    import os
    import signal
    import subprocess
    import sys

    save = tmp_path / "sub" / "t.json"
    env = dict(os.environ, PYTHONUNBUFFERED="1", COLUMNS="200")
    proc = subprocess.Popen([sys.executable, "-m", "ambinav.cli", "chat", "--map",
                             str(CORPUS / "meeting-room-1.json"), "--save", str(save)],
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)
    try:
        proc.stdin.write(b"Please go to the chair.\n")
        proc.stdin.flush()
        seen = _read_until(proc, "robot asks:")
        seen += _read_until(proc, "you> ", timeout=10)
        assert "robot asks:" in seen and seen.rstrip().endswith("you>"), seen
        proc.send_signal(signal.SIGINT)  # at the prompt, as a person pressing Ctrl-C would
        out, err = proc.communicate(timeout=30)
    finally:
        proc.kill()
    assert proc.returncode == 130 and err.decode() == "error: interrupted.\n"
    assert f"transcript -> {save}" in out.decode()
    assert [t["text"] for t in json.loads(save.read_text())["turns"]] == ["Please go to the chair."]


def test_chat_unwritable_save_fails_at_start(tmp_path, capsys):
    from ambinav.cli import main

    (tmp_path / "afile").write_text("x")
    for save, want in [(tmp_path, f"error: --save: {tmp_path} is a directory, not a file.\n"),
                       (tmp_path / "afile" / "t.json", f"error: {tmp_path / 'afile'}: exists and is not a "
                                                       "directory.\n")]:
        with pytest.raises(SystemExit) as e:  # stdin is not read: the check comes before the first turn
            main(["chat", "--map", str(CORPUS / "meeting-room-1.json"), "--save", str(save)])
        assert e.value.code == 2
        assert capsys.readouterr().err == want


def test_no_wait_looks_beyond_the_candidates(rooms):
    s = DialogueSession(rooms["meeting-room-1"])
    assert s.turn("Go to the black chair").candidates == ["c1", "c3", "c4", "c6", "c7", "c8"]
    assert s.turn("no wait, the red one").candidates == ["c2", "c5"]
    res = s.turn("the blue one")  # no leading 'no': a turn that leaves nothing keeps the set
    assert res.candidates == ["c2", "c5"] and "None of the candidates is 'the blue one'" in res.reply


def test_it_is_the_object_just_found(rooms):
    s = DialogueSession(rooms["meeting-room-1"])
    s.turn("Go to the white chair")
    res = s.turn("no, the black one next to it")
    assert "refers to" not in res.reply and "c9" not in res.candidates


def test_a_row_of_look_alikes_is_asked_by_place(rooms):
    s = DialogueSession(rooms["cafeteria"])
    assert s.turn("Go to the stool next to the counter closest to you").candidates == ["B1"]
    res = s.turn("the other one")
    assert len(res.candidates) == 5 and "the second from the left" in res.question
    assert [c["id"] for c in res.choices] == ["B6", "B5", "B3", "B2"]
    assert s.turn(res.choices[1]["label"]).candidates == ["B5"]


def test_same_but_another_colour_restates_the_description(rooms):
    s = DialogueSession(rooms["meeting-room-1"])
    assert s.turn("Go to the white chair").candidates == ["c9"]
    assert s.turn("same but red").candidates == ["c2", "c5"]
    assert s.turn("the same but black and high").candidates == ["c8"]
