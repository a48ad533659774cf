import numpy as np
import pytest

from ambinav.errors import InputError
from ambinav.mapping.occupancy import FREE, OCCUPIED, UNKNOWN, OccupancyGrid


def test_map_server_files_round_trip_exactly(tmp_path):
    rng = np.random.default_rng(0)
    data = rng.choice(np.array([FREE, OCCUPIED, UNKNOWN], np.int8), size=(37, 53))
    grid = OccupancyGrid(data, 0.05, (-1.0, -2.0, 0.0))
    grid.save(tmp_path / "map.yaml")
    back = OccupancyGrid.load(tmp_path / "map.yaml")
    np.testing.assert_array_equal(back.data, data)
    assert back.resolution == 0.05 and back.origin == (-1.0, -2.0, 0.0)
    pgm = (tmp_path / "map.pgm").read_bytes()
    assert pgm.startswith(b"P5\n53 37\n255\n")


def test_world_cell_conversions_agree():
    grid = OccupancyGrid(np.zeros((10, 20), np.int8), 0.1, (1.0, 2.0, 0.0))
    rc = grid.world_to_cell([[1.05, 2.95]])
    assert rc.tolist() == [[9, 0]]
    np.testing.assert_allclose(grid.cell_to_world(rc), [[1.05, 2.95]])


def test_malformed_yaml_is_one_clear_error(tmp_path):
    (tmp_path / "map.yaml").write_text("image: map.pgm\nresolution: [oops\n")
    with pytest.raises(InputError, match="map.yaml"):
        OccupancyGrid.load(tmp_path / "map.yaml")
