"""``ambinav demo`` end to end, as ``make demo`` runs it: the real command in a subprocess."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import cv2
import pytest

from ambinav.perception.models import model_dirs
from ambinav.perception.ssd import MODEL_FILE

pytestmark = pytest.mark.skipif(not any((d / MODEL_FILE).is_file() for d in model_dirs()),
                                reason="the SSD model is not fetched (make models)")


@pytest.mark.slow
def test_demo_end_to_end(tmp_path):
    out = tmp_path / "demo"
    p = subprocess.run([sys.executable, "-m", "ambinav.cli", "demo", "--out", str(out)],
                       capture_output=True, text=True, timeout=180)
    assert p.returncode == 0, p.stderr[-2000:] + p.stdout[-2000:]
    s = json.loads((out / "summary.json").read_text())
    for key in ("target", "arrived", "distance_to_goal", "turns", "timings"):
        assert key in s
    assert s["arrived"] is True and s["distance_to_goal"] < 0.15
    assert s["turns"] >= 2 and s["dialogue"][0]["question"]  # the robot asked
    assert len(s["dialogue"][0]["candidates"]) > 1 and s["dialogue"][-1]["candidates"] == [s["target"]]
    assert s["scene_target"].startswith("chair")  # the robot went to a real chair
    for stage in ("generate", "render", "map", "dialogue", "mission", "plan", "drive", "report", "total"):
        assert s["timings"][stage] >= 0
    assert s["timings"]["total"] < 60
    # ssd did the chairs; the simulator only what no offline model knows, and it says so
    assert "SSD" in s["perception"][0] and "simulator" in " ".join(s["perception"])
    omap = json.loads((out / "objects.json").read_text())
    assert omap["detector"] == "ssd" and "chair" not in omap["sim_fallback"]
    html = (out / "report.html").read_text()
    for v in s["images"]["views"]:
        assert v["file"] in html and cv2.imread(str(out / v["file"])) is not None
    assert "map.png" in html and cv2.imread(str(out / "map.png")).shape[0] > 100
    assert s["dialogue"][0]["user"] in html and "Timings" in html
    assert "perception:" in p.stdout and "arrived" in p.stdout and str(Path(out / "report.html")) in p.stdout
