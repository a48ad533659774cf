"""What each image strategy shows of a sweep."""

import pytest

from ambinav.errors import InputError
from ambinav.vlm.tokens import image_tokens
from ambinav.vlm.views import show


def test_multi_marks_every_mapped_object_per_view(room):
    omap, sweep = room
    s = show("multi", omap, sweep)
    assert len(s.images) == 8 and all(im.shape == (240, 320, 3) for im in s.images)
    assert s.marked[0] == {"chair1", "chair2", "table1"} and s.marked[1] == {"chair1"} and s.marked[3] == set()
    assert s.details == ["high"] * 8
    assert (s.images[0] != sweep.views[0].rgb).any()  # marks drawn
    assert (s.images[3] == sweep.views[3].rgb).all()  # nothing mapped there


@pytest.mark.parametrize("strategy, rows, cols", [("grid", 3, 3), ("strip", 1, 8)])
def test_grid_and_strip_are_one_image_with_numbered_panels(room, strategy, rows, cols):
    omap, sweep = room
    s = show(strategy, omap, sweep)
    assert len(s.images) == 1 and s.n == 8 and (s.rows, s.cols) == (rows, cols)
    h, w = s.images[0].shape[:2]
    assert w >= cols * 320 and h >= rows * 240


def test_focused_sends_few_crops_marking_only_candidates(room):
    omap, sweep = room
    s = show("focused", omap, sweep, candidates=["chair1", "chair2", "chair4"])
    # chair1 and chair2 are both in view 0, chair4 only in view 5: two crops
    assert [src["view"] for src in s.sources] == [0, 5]
    assert s.marked == [{"chair1", "chair2"}, {"chair4"}]
    assert "table1" not in set().union(*s.marked)
    for img, detail, boxes in zip(s.images, s.details, s.boxes, strict=True):
        h, w = img.shape[:2]
        assert detail == "low" and max(h, w) <= 512
        for b in boxes.values():  # every marked box lies inside what is sent
            assert 0 <= b[0] < b[2] <= w + 1e-6 and 0 <= b[1] < b[3] <= h + 1e-6
    assert all(v == 1.0 for vis in s.visible for v in vis.values())
    multi = sum(image_tokens(320, 240, "high") for _ in range(8))
    assert sum(image_tokens(i.shape[1], i.shape[0], d) for i, d in zip(s.images, s.details, strict=True)) < multi / 4


def test_focused_reports_candidates_it_cannot_show(room):
    omap, sweep = room
    omap2 = type(omap)([o for o in omap.objects], omap.snapshot_points)
    s = show("focused", omap2, sweep, candidates=["chair3", "ghost"])
    assert s.marked == [{"chair3"}] and s.hidden == ["ghost"]


def test_unknown_strategy(room):
    with pytest.raises(InputError, match="strategy"):
        show("mosaic", *room)
