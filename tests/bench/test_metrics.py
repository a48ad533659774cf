"""The paper's metrics on hand-computed items, and Table I's T column from its other columns."""

import numpy as np
import pytest

from ambinav.bench import metrics
from ambinav.bench.metrics import PAPER_TABLE1, aggregate, item_a, item_b, level1_errors


def test_type_a_found_at_turn_1():
    r = item_a([["c4"], ["c4"], ["c4"]], "c4")
    assert r["alpha"] == 1 and r["SR"] == 1.0 and r["AS"] == 1.0
    assert r["T"] == pytest.approx(1.0)


def test_type_a_found_at_turn_k():
    # turn 1: {c1, c4} holds the target among 2 -> 1/2; turn 2: {c1} misses -> 0; turn 3: {c4} -> 1
    r = item_a([["c1", "c4"], ["c1"], ["c4"]], "c4")
    assert r["alpha"] == 3
    assert r["SR"] == pytest.approx(1 / 3)
    assert r["AS"] == pytest.approx((0.5 + 0 + 1) / 3)
    assert r["T"] == pytest.approx(0.8 / 3 + 0.2 * 0.5)


def test_type_a_never_found():
    r = item_a([["c1", "c4"], ["c1"]], "c4")
    assert r["alpha"] == 3 and r["SR"] == 0.0 and r["AS"] == 0.0 and r["T"] == 0.0


def test_type_a_empty_predictions_count_as_misses():
    r = item_a([[], ["c4"]], "c4")
    assert r["alpha"] == 2
    assert r["SR"] == pytest.approx(0.5)
    assert r["AS"] == pytest.approx(0.5)  # (0/max(1,0) + 1/1) / 2


def test_type_a_wrong_unique_answer_before_the_right_one():
    r = item_a([["c1"], ["c4"]], "c4")
    assert r["alpha"] == 2 and r["SR"] == pytest.approx(0.5) and r["AS"] == pytest.approx(0.5)


def test_type_a_stopped_early_uses_the_dialogue_length():
    # the run stopped after turn 2 of a 4-turn dialogue because the target was unique
    r = item_a([["c1", "c4"], ["c4"]], "c4", k=4)
    assert r["alpha"] == 2 and r["SR"] == pytest.approx(3 / 4)
    assert r["AS"] == pytest.approx((0.5 + 1) / 2)


def test_type_a_lambdas_are_configurable():
    r = item_a([["c1", "c4"], ["c4"]], "c4", lambda_sr=0.5, lambda_as=0.5)
    assert r["T"] == pytest.approx(0.5 * 0.5 + 0.5 * 0.75)


def test_type_b_right_at_the_end():
    truth = [["c1", "c2", "c3", "c4"], ["c2", "c4"], ["c4"]]
    preds = [["c1", "c2", "c3"], ["c2", "c4", "c5"], ["c4"]]
    r = item_b(preds, truth, "c4")
    assert r["AR"] == 1.0
    assert r["NS"] == pytest.approx((3 / 4 + 2 / 3 + 1) / 3)
    assert r["T"] == pytest.approx(0.6 + 0.4 * r["NS"])


def test_type_b_wrong_unique_answer_at_the_end():
    r = item_b([["c1", "c4"], ["c1"]], [["c1", "c4"], ["c4"]], "c4")
    assert r["AR"] == 0.0
    assert r["NS"] == pytest.approx((1 + 0) / 2)
    assert r["T"] == pytest.approx(0.2)


def test_type_b_empty_predictions_and_unplayed_turns():
    r = item_b([[]], [["c1", "c4"], ["c4"]], "c4")
    assert r["AR"] == 0.0 and r["NS"] == 0.0
    # an empty truth and an empty prediction: the union is empty and counts 1
    assert item_b([[]], [[]], "c4")["NS"] == 1.0


def test_table1_t_column_follows_from_the_other_columns():
    off = []
    for row, (first, second, t) in PAPER_TABLE1.items():
        kind = "A" if row in ("Meeting room I", "Office") else "B"
        total = metrics.total_a(first, second) if kind == "A" else metrics.total_b(first, second)
        if abs(round(total, 3) - t) > 0.0011:
            off.append(row)
    # Cafeteria-3 is printed as 0.993, but 0.6 * 1 + 0.4 * 0.972 = 0.989: the paper's own slip
    assert off == ["Cafeteria-3"]
    assert round(metrics.total_a(0.636, 0.79), 3) == 0.667
    assert round(metrics.total_a(0.866, 0.835), 2) == 0.86
    assert round(metrics.total_b(0.8, 0.759), 3) == 0.784
    assert round(metrics.total_b(1.0, 0.783), 3) == 0.913


def test_aggregate_is_the_mean_of_items():
    items = [item_a([["c4"]], "c4"), item_a([["c1"], ["c4"]], "c4")]
    agg = aggregate(items, "A")
    assert agg["n"] == 2 and agg["SR"] == pytest.approx(0.75)
    assert agg["T"] == pytest.approx(np.mean([it["T"] for it in items]))
    assert aggregate([], "B") == {"type": "B", "n": 0, "AR": None, "NS": None, "T": None}


def test_level1_error_statistics():
    est = np.array([[0.0, 0.0], [1.0, 1.0], [3.0, 0.0]])
    gt = np.array([[0.0, 0.5], [1.0, 0.0], [0.0, 4.0]])
    s = level1_errors(est, gt, n_truth=4)
    assert s["found"] == 3 and s["found_share"] == pytest.approx(0.75)
    assert s["mean"] == pytest.approx((0.5 + 1 + 5) / 3)
    assert s["min"] == pytest.approx(0.5) and s["max"] == pytest.approx(5.0)
    assert s["std"] == pytest.approx(np.std([0.5, 1, 5]))
    assert level1_errors(np.zeros((0, 2)), np.zeros((0, 2)), n_truth=2)["mean"] is None
