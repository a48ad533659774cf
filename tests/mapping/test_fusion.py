"""Fusion of one cluster's observations: a view that looks uncut but saw only part of a long
table is outreached by the union of what every view saw."""

import numpy as np

from ambinav.mapping.fusion import Observations, footprints, fuse_clusters


def _observations(category, centers, sizes, truncated, seen):
    """Observations of one cluster: centers (k, 2), sizes (k, 2), seen (k, 4) x0, x1, y0, y1 of
    the points each view saw (yaw 0 everywhere)."""
    k = len(centers)
    c = np.c_[np.asarray(centers, float), np.full(k, 0.5)]
    s = np.c_[np.asarray(sizes, float), np.full(k, 1.0)]
    visible = np.array([[[x1, y1], [x0, y1], [x0, y0], [x1, y0]] for x0, x1, y0, y1 in seen], float)
    return Observations(view=np.arange(k), det=np.zeros(k, int), category=np.array([category] * k, object),
                        score=np.ones(k), bbox=np.zeros((k, 4)), center=c, size=s, yaw=np.zeros(k),
                        weight=np.where(truncated, 15.0, 100.0), truncated=np.array(truncated),
                        n_points=np.full(k, 300), visible=visible, tol=np.full(k, 0.05))


def test_an_uncut_view_that_saw_part_of_a_long_table_is_outreached_by_the_union():
    # a 2.6 x 0.5 m table centred at (1.7, 3.5): the uncut view saw its right 1.0 m only
    obs = _observations("table", [(2.45, 3.5), (1.9, 3.5), (1.2, 3.5)], [(1.0, 0.45), (1.6, 0.8), (1.6, 0.8)],
                        [False, True, True], [(1.95, 2.95, 3.27, 3.73), (1.0, 2.9, 3.26, 3.74), (0.42, 1.4, 3.27, 3.72)])
    center, size, yaw, _ = fuse_clusters(obs, np.zeros(3, int))
    assert abs(size[0, 0] - 2.55) < 0.1 and size[0, 1] < 0.6
    assert np.hypot(*(center[0, :2] - (1.7, 3.5))) < 0.1
    assert footprints(center, size, yaw).shape == (1, 4, 2)


def test_a_long_union_of_a_small_thing_is_not_taken():
    # chair-sized views spread over 1.3 m are two chairs or one seen in very different places
    obs = _observations("chair", [(1.0, 1.0), (1.6, 1.0)], [(0.5, 0.46), (0.55, 0.55)], [False, True],
                        [(0.75, 1.25, 0.77, 1.23), (1.5, 2.05, 0.75, 1.25)])
    center, size, _, _ = fuse_clusters(obs, np.zeros(2, int))
    assert np.allclose(center[0, :2], (1.0, 1.0)) and size[0, 0] < 0.6  # the uncut view's estimate
