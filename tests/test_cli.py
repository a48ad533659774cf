"""The command line's error contract: one line starting with 'error:' and a non-zero exit."""

import json
import signal
import subprocess
import sys
import time

import pytest

from ambinav.cli import main


def run(argv, capsys):
    with pytest.raises(SystemExit) as e:
        main(argv)
    out = capsys.readouterr()
    return e.value.code, out.out, out.err


@pytest.mark.parametrize("argv, words", [
    (["map", "--out", "x"], "Missing argument"),
    (["--bogus"], "No such option: --bogus"),
    (["sim", "render", "scene.json", "--out", "o", "--width", "wide"], "--width"),
    (["bench", "run", "d.json"], "Missing option '--out'"),
])
def test_usage_errors_are_one_line(argv, words, capsys):
    code, out, err = run(argv, capsys)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("error: ") and words in err
    assert "--help" in err  # says where to look


def test_help_and_success_exit_zero(capsys):
    assert run(["--help"], capsys)[0] == 0
    code, out, _ = run(["version"], capsys)
    assert code == 0 and out.strip()


def test_no_arguments_show_the_help(capsys):
    code, out, _ = run([], capsys)
    assert code == 2 and "Usage" in out


def test_unwritable_output_is_one_line(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    code, _, err = run(["sim", "generate", "--space", "office", "--out", str(blocker / "sub" / "scene.json")], capsys)
    assert code == 2 and err.count("\n") == 1
    assert err.startswith(f"error: {blocker / 'sub'}") and "not a directory" in err


def test_ctrl_c_is_one_line(tmp_path):
    omap = tmp_path / "objects.json"
    omap.write_text(json.dumps({"objects": [{"id": "chair1", "category": "chair", "center": [1, 2, 0.4]}]}))
    p = subprocess.Popen([sys.executable, "-m", "ambinav.cli", "chat", "--map", str(omap)], stdin=subprocess.PIPE,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        seen = ""
        deadline = time.monotonic() + 60
        while "you>" not in seen and p.poll() is None and time.monotonic() < deadline:
            seen += p.stdout.read(1)
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=30)
    finally:
        p.kill()
    assert p.returncode == 130
    assert err == "error: interrupted.\n"


def test_a_file_in_the_way_of_an_output_folder(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    code, _, err = run(["sim", "generate", "--space", "office", "--out", str(blocker / "scene.json")], capsys)
    assert code == 2 and err == f"error: {blocker}: exists and is not a directory.\n"
