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


@pytest.fixture
def saved(tmp_path):
    OccupancyGrid(np.zeros((4, 6), np.int8), 0.05, (0.0, 0.0, 0.0)).save(tmp_path / "map.yaml")
    return tmp_path


def test_the_image_given_for_the_yaml_is_one_clear_error(saved):
    with pytest.raises(InputError, match=r"map.pgm: not a text file; give the map's .yaml"):
        OccupancyGrid.load(saved / "map.pgm")


@pytest.mark.parametrize("extra, words", [
    ("occupied_thresh: high\n", "occupied_thresh and free_thresh must be numbers"),
    ("negate: maybe\n", "negate 0 or 1"),
    ("free_thresh: 0.9\noccupied_thresh: 0.2\n", "free_thresh <= occupied_thresh"),
])
def test_bad_thresholds_are_one_clear_error(saved, extra, words):
    (saved / "t.yaml").write_text("image: map.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n" + extra)
    with pytest.raises(InputError, match=words):
        OccupancyGrid.load(saved / "t.yaml")


@pytest.mark.parametrize("meta", ["resolution: .nan\norigin: [0, 0, 0]", "resolution: 0.05\norigin: [0, .inf, 0]"])
def test_non_finite_resolution_or_origin(saved, meta):
    (saved / "t.yaml").write_text(f"image: map.pgm\n{meta}\n")
    with pytest.raises(InputError, match="finite"):
        OccupancyGrid.load(saved / "t.yaml")


@pytest.mark.parametrize("pgm", [b"P5\n6 4", b"P5\n# a comment with no end", b"P5\nsix 4\n255\n"])
def test_cut_off_pgm_header(saved, pgm):
    (saved / "map.pgm").write_bytes(pgm)
    with pytest.raises(InputError, match="PGM header"):
        OccupancyGrid.load(saved / "map.yaml")
