import numpy as np
import pytest

from ambinav.marks.compose import grid, strip
from ambinav.marks.draw import annotate, id_color, layout_tags, text_color


def _overlap(a, b):
    ix = np.clip(np.minimum(a[:, None, 2], b[None, :, 2]) - np.maximum(a[:, None, 0], b[None, :, 0]), 0, None)
    iy = np.clip(np.minimum(a[:, None, 3], b[None, :, 3]) - np.maximum(a[:, None, 1], b[None, :, 1]), 0, None)
    return ix * iy


def test_no_boxes_gives_an_unchanged_copy():
    img = np.full((48, 64, 3), 90, np.uint8)
    out = annotate(img, np.zeros((0, 4)), [])
    assert out is not img and (out == img).all()


def test_box_and_tag_drawn_in_the_id_colour_above_the_box():
    img = np.zeros((240, 320, 3), np.uint8)
    out = annotate(img, [[100, 100, 200, 200]], ["chair7"])
    color = np.array(id_color("chair7"))
    assert (out[100, 150] == color).all()  # top edge of the box
    tags, _ = layout_tags([[100, 100, 200, 200]], ["chair7"], (240, 320))
    x1, y1, x2, y2 = tags[0]
    assert y2 == pytest.approx(100) and x1 == pytest.approx(100)  # OpenCV style: on top of the box
    assert (out[int(y1) + 1, int(x1) + 1] == color).all()  # filled tag


def test_tags_stay_inside_the_image():
    boxes = [[-30, -20, 40, 30], [600, 400, 700, 500], [0, 0, 5, 5]]
    tags, _ = layout_tags(boxes, ["chair1", "table12", "cup3"], (480, 640))
    assert (tags[:, :2] >= 0).all() and (tags[:, 2] <= 640).all() and (tags[:, 3] <= 480).all()


def test_150_chairs_get_readable_mostly_separate_tags():
    # A cafeteria view: 150 small chair boxes in crowded rows.
    rng = np.random.default_rng(0)
    xy = np.stack(np.meshgrid(np.arange(15) * 42 + 5, np.arange(10) * 40 + 60), -1).reshape(-1, 2)
    xy = xy + rng.integers(-6, 6, xy.shape)
    boxes = np.c_[xy, xy + [34, 30]]
    ids = [f"chair{i + 1}" for i in range(150)]
    tags, _ = layout_tags(boxes, ids, (480, 640))
    ov = _overlap(tags, tags)
    np.fill_diagonal(ov, 0)
    area = (tags[:, 2] - tags[:, 0]) * (tags[:, 3] - tags[:, 1])
    covered = ov.sum(axis=1) / area
    assert np.mean(covered < 0.05) > 0.8  # most tags are free of any other
    assert (tags[:, 3] - tags[:, 1]).min() >= 12  # text at least ~10 px high
    out = annotate(np.full((480, 640, 3), 200, np.uint8), boxes, ids)
    assert out.shape == (480, 640, 3)


def test_only_highlighted_ids_get_thicker_boxes():
    img = np.zeros((200, 200, 3), np.uint8)
    out = annotate(img, [[20, 60, 80, 150], [110, 60, 180, 150]], ["a", "b"], highlight={"b"})
    a_edge = (out[100, 18:24] != 0).any(axis=1).sum()
    b_edge = (out[100, 108:114] != 0).any(axis=1).sum()
    assert b_edge > a_edge


@pytest.mark.parametrize("fill, text", [((255, 225, 25), (0, 0, 0)), ((0, 0, 128), (255, 255, 255)),
                                        ((230, 25, 75), (255, 255, 255)), ((250, 250, 250), (0, 0, 0))])
def test_label_colour_contrasts_with_the_tag(fill, text):
    assert text_color(fill) == text


def test_grid_and_strip_sizes_and_view_numbers():
    views = [np.full((48, 64, 3), 30 * i, np.uint8) for i in range(8)]
    g = grid(views, size=(672, 336))
    assert g.shape == (336, 672, 3)
    s = strip(views, height=60, number_height=20)
    assert s.shape[0] == 60 + 8 and s.shape[1] == 8 * 80 + 9 * 4
    # The number tag is white in every cell's top-left corner.
    assert (s[4 + 3, 4 + 3] == 255).all() and (s[4 + 3, 4 + 80 + 4 + 3] == 255).all()
    bare = strip(views, height=60, numbers=False)
    assert (bare[4 + 3, 4 + 3] == 0).all()
    vert = strip(views, height=60, vertical=True)
    assert vert.shape[1] == 80 + 8
    with pytest.raises(ValueError):
        grid([])
