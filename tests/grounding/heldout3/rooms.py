"""The two hand-made rooms of the third held-out corpus: a hotel lobby and a workshop.

    from rooms import LOBBY, WORKSHOP   # objects.json dicts

Rows: (id, category, x, y, z of the base, size x, y, z, yaw in degrees, colour, front in degrees).
"""

from __future__ import annotations

from geo import room

# The robot stands inside the entrance looking north (+y) at the reception desk; west (-x) is its left.
LOBBY = room((6.0, 1.5, 1.5708), [
    ("door1", "door", 6.0, 0.05, 0.0, 0.08, 1.8, 2.2, 90, "glass", None),
    ("receptiondesk1", "reception desk", 6.0, 8.0, 0.0, 3.0, 0.8, 1.1, 0, "wood", None),
    ("laptop1", "laptop", 5.2, 8.0, 1.1, 0.34, 0.25, 0.03, 0, "silver", None),
    ("bell1", "bell", 6.8, 7.8, 1.1, 0.1, 0.1, 0.08, 0, "gold", None),
    ("sofa1", "sofa", 2.0, 5.0, 0.0, 0.9, 2.0, 0.8, 0, "gray", 0),
    ("coffeetable1", "coffee table", 3.3, 5.0, 0.0, 0.6, 1.0, 0.45, 0, "wood", None),
    ("vase1", "vase", 3.3, 5.1, 0.45, 0.15, 0.15, 0.3, 0, "white", None),
    ("armchair1", "armchair", 4.5, 5.7, 0.0, 0.8, 0.8, 0.9, 0, "red", 180),
    ("armchair2", "armchair", 4.5, 4.3, 0.0, 0.8, 0.8, 0.9, 0, "red", 180),
    ("sofa2", "sofa", 10.0, 5.0, 0.0, 0.9, 2.0, 0.8, 0, "brown", 180),
    ("coffeetable2", "coffee table", 8.7, 5.0, 0.0, 0.6, 1.0, 0.45, 0, "black", None),
    ("book1", "book", 8.7, 4.8, 0.45, 0.2, 0.3, 0.04, 0, "blue", None),
    ("armchair3", "armchair", 7.5, 5.7, 0.0, 0.8, 0.8, 0.9, 0, "green", 0),
    ("armchair4", "armchair", 7.5, 4.3, 0.0, 0.8, 0.8, 0.9, 0, "beige", 0),
    ("floorlamp1", "floor lamp", 1.2, 6.4, 0.0, 0.4, 0.4, 1.7, 0, "black", None),
    ("floorlamp2", "floor lamp", 10.8, 6.4, 0.0, 0.4, 0.4, 1.7, 0, "white", None),
    ("pottedplant1", "potted plant", 4.6, 0.5, 0.0, 0.5, 0.5, 1.2, 0, "green", None),
    ("pottedplant2", "potted plant", 7.4, 0.5, 0.0, 0.5, 0.5, 1.2, 0, "green", None),
    ("pottedplant3", "potted plant", 11.4, 8.5, 0.0, 0.6, 0.6, 1.6, 0, "green", None),
    ("luggagecart1", "luggage cart", 9.6, 2.0, 0.0, 1.0, 0.6, 1.8, 0, "gold", None),
    ("suitcase1", "suitcase", 8.3, 1.9, 0.0, 0.45, 0.25, 0.7, 0, "red", None),
    ("suitcase2", "suitcase", 2.8, 2.0, 0.0, 0.45, 0.25, 0.7, 0, "black", None),
    ("tv1", "tv", 11.95, 5.0, 1.5, 0.08, 1.3, 0.75, 180, "black", 180),
    ("trashcan1", "trash can", 11.5, 0.5, 0.0, 0.35, 0.35, 0.6, 0, "gray", None),
    ("trashcan2", "trash can", 0.5, 8.5, 0.0, 0.35, 0.35, 0.6, 0, "gray", None),
])

# The robot stands by the south wall looking north (+y) across three workbenches; west is its left.
WORKSHOP = room((5.0, 0.9, 1.5708), [
    ("door1", "door", 2.5, 0.05, 0.0, 0.08, 1.0, 2.1, 90, "gray", None),
    ("workbench1", "workbench", 2.0, 3.0, 0.0, 2.0, 0.8, 0.9, 0, "wood", None),
    ("workbench2", "workbench", 5.0, 3.0, 0.0, 2.0, 0.8, 0.9, 0, "gray", None),
    ("workbench3", "workbench", 8.0, 3.0, 0.0, 2.0, 0.8, 0.9, 0, "wood", None),
    ("workbench4", "workbench", 5.0, 6.5, 0.0, 3.2, 0.9, 0.9, 0, "blue", None),
    ("stool1", "stool", 2.0, 2.2, 0.0, 0.35, 0.35, 0.65, 0, "black", None),
    ("stool2", "stool", 5.0, 2.2, 0.0, 0.35, 0.35, 0.65, 0, "black", None),
    ("stool3", "stool", 7.5, 2.2, 0.0, 0.35, 0.35, 0.65, 0, "red", None),
    ("stool4", "stool", 8.5, 2.2, 0.0, 0.35, 0.35, 0.65, 0, "black", None),
    ("stool5", "stool", 5.0, 7.3, 0.0, 0.35, 0.35, 0.65, 0, "red", None),
    ("desk1", "desk", 1.2, 7.3, 0.0, 1.4, 0.7, 0.75, 0, "white", None),
    ("officechair1", "office chair", 1.2, 6.6, 0.0, 0.6, 0.6, 1.1, 0, "black", 90),
    ("laptop1", "laptop", 1.2, 7.3, 0.75, 0.34, 0.25, 0.03, 0, "black", None),
    ("toolbox1", "toolbox", 1.6, 3.0, 0.9, 0.5, 0.25, 0.25, 0, "red", None),
    ("toolbox2", "toolbox", 8.0, 3.0, 0.0, 0.5, 0.25, 0.25, 0, "red", None),
    ("toolbox3", "toolbox", 9.4, 6.5, 0.0, 0.6, 0.3, 0.3, 0, "blue", None),
    ("drill1", "drill", 5.3, 3.0, 0.9, 0.25, 0.08, 0.25, 0, "yellow", None),
    ("lamp1", "lamp", 8.6, 3.2, 0.9, 0.2, 0.2, 0.45, 0, "black", None),
    ("bucket1", "bucket", 2.5, 3.0, 0.0, 0.3, 0.3, 0.35, 0, "blue", None),
    ("drillpress1", "drill press", 9.3, 1.2, 0.0, 0.5, 0.7, 1.6, 0, "gray", None),
    ("shelf1", "shelf", 0.3, 4.8, 0.0, 0.4, 2.0, 2.0, 0, "gray", None),
    ("shelf2", "shelf", 9.7, 4.3, 0.0, 0.4, 2.0, 2.0, 0, "gray", None),
    ("fireextinguisher1", "fire extinguisher", 4.0, 0.2, 0.0, 0.2, 0.2, 0.6, 0, "red", None),
    ("fireextinguisher2", "fire extinguisher", 9.8, 7.7, 0.0, 0.2, 0.2, 0.6, 0, "red", None),
    ("trashcan1", "trash can", 0.5, 0.5, 0.0, 0.35, 0.35, 0.6, 0, "gray", None),
    ("trashcan2", "trash can", 6.6, 0.4, 0.0, 0.35, 0.35, 0.6, 0, "green", None),
    ("ladder1", "ladder", 7.2, 7.6, 0.0, 0.5, 0.1, 2.2, 0, "gray", None),
])
