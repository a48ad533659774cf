import numpy as np

from ambinav.geometry.camera import Pose2D
from ambinav.mapping.draw_map import draw_object_map
from ambinav.mapping.fusion import footprint
from ambinav.mapping.objectmap import MapObject, ObjectMap, SnapshotPoint
from ambinav.mapping.occupancy import FREE, OCCUPIED, OccupancyGrid
from ambinav.marks.draw import id_color


def _map():
    c = np.array([2.0, 1.5, 0.45])
    o = MapObject("chair1", "chair", c, np.array([0.6, 0.6, 0.9]), 0.0, footprint=footprint(c, [0.6, 0.6], 0.0))
    return ObjectMap([o, MapObject("cup1", "cup", np.array([3.0, 3.0, 0.8]))], [SnapshotPoint("p1", Pose2D(1, 1, 0))])


def test_objects_drawn_on_the_occupancy_grid_north_up():
    data = np.full((80, 100), FREE, np.int8)  # 5 x 4 m at 5 cm
    data[0, :] = OCCUPIED  # the southern wall: bottom row of the image
    grid = OccupancyGrid(data, 0.05, (0.0, 0.0, 0.0))
    img = draw_object_map(_map(), grid, px_per_m=40)
    assert img.shape == (160, 200, 3)
    assert (img[-1, 100] < 80).all() and (img[0, 100] > 200).all()
    # Near the chair's footprint corner (x=1.75, y=1.25) the chair's colour shows.
    r, c = 160 - int(1.3 * 40), int(1.8 * 40)
    col = np.array(id_color("chair1"), float)
    assert np.abs(img[r, c].astype(float) - col).sum() < np.abs(255 - col).sum()


def test_without_a_grid_the_canvas_covers_the_objects():
    img = draw_object_map(_map())
    assert img.ndim == 3 and min(img.shape[:2]) > 100
    assert (img != 255).any()


def test_an_object_with_a_front_gets_an_arrow_out_of_that_side():
    omap = _map()
    chair = omap.objects[0]
    plain = draw_object_map(omap, px_per_m=40)
    chair.front = 0.0  # facing +x: the arrow leaves the footprint on its right
    img = draw_object_map(omap, px_per_m=40)
    changed = np.argwhere((img != plain).any(axis=2))
    # Pixels change right of the chair's front side (x = 2.3 m) only: an arrow 0.3 m long.
    assert len(changed) and changed[:, 1].min() >= int(2.3 * 40) - 3 and changed[:, 1].max() >= int(2.5 * 40)
