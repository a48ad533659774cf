import json

import numpy as np
import pytest

from ambinav.errors import InputError, NotFoundError
from ambinav.mapping.objectmap import ObjectMap


def test_minimal_map_loads_and_round_trips_unknown_fields(tmp_path):
    src = {"objects": [{"id": "chair1", "category": "Office Chair", "center": [1, 2], "mood": "x"}],
           "snapshot_points": [{"id": "p1", "pose": [0, 0, 0]}], "source": "external"}
    p = tmp_path / "objects.json"
    p.write_text(json.dumps(src))
    omap = ObjectMap.load(p)
    obj = omap.get("chair1")
    assert obj.category == "office chair"
    np.testing.assert_allclose(obj.center, [1, 2, 0])
    omap.save(tmp_path / "out.json")
    again = json.loads((tmp_path / "out.json").read_text())
    assert again["objects"][0]["mood"] == "x" and again["source"] == "external"
    assert ObjectMap.load(tmp_path / "out.json").viewpoint().x == 0


@pytest.mark.parametrize("text, needle", [
    ("{", "not valid JSON"),
    ('{"objects": [{"id": "a", "center": [0, 0]}]}', "'category'"),
    ('{"objects": [{"id": "a", "category": "chair", "center": [0, "q"]}]}', "center"),
    ('{"objects": [{"id": "a", "category": "c", "center": [0, 0]}, {"id": "a", "category": "c", "center": [1, 1]}]}', "twice"),
    ('[]', "'objects'"),
])
def test_malformed_maps_name_the_fault(tmp_path, text, needle):
    p = tmp_path / "objects.json"
    p.write_text(text)
    with pytest.raises(InputError, match=needle):
        ObjectMap.load(p)


@pytest.mark.parametrize("field, needle", [
    ({"attributes": [1]}, r"attributes: expected an object of name: value"),  # was a TypeError
    ({"footprint": [[0, 0], [1]]}, r"footprint: expected a list of at least 3 \[x, y\] points"),  # ValueError
    ({"footprint": "x"}, "footprint: expected a list of at least 3"),
    ({"size": [-1, 1, 1]}, "size: extents must not be negative"),
    ({"color": ["red"]}, "color: expected a colour name"),
    ({"views": [{"sweep": "p1", "view": 0, "bbox": [0, 0, float("nan"), 5]}]}, r"views\[0\]: needs sweep, view and bbox"),
    ({"views": [{"sweep": "p1", "view": 0, "bbox": [0, 0, 5]}]}, r"views\[0\]: needs sweep, view and bbox"),
    ({"id": " "}, "'id' and 'category' must not be empty"),
    ({"category": ""}, "'id' and 'category' must not be empty"),
])
def test_malformed_optional_fields_name_the_field(field, needle):
    obj = {"id": "chair1", "category": "chair", "center": [1, 2, 0.4], **field}
    with pytest.raises(InputError, match=needle):
        ObjectMap.from_dict({"objects": [obj]})


def test_unknown_id_is_not_found():
    with pytest.raises(NotFoundError, match="piano1"):
        ObjectMap().get("piano1")
