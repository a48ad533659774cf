# An external dataset with only id, category and centre: no sizes, no heights, no viewpoint.
map: flat.json
dialogues:
- ["Go to the chair => a1 a2 a3", "the one closest to the window => a1"]
- ["Go to the chair next to the table => a1 a2 a3"]
- ["Go to the chair => a1 a2 a3", "the one on the left => a1 a2 a3"]
- ["Go to the chair farthest from the trash can => a1"]
- ["Go to the table next to a3 => b2"]
- ["Go to the chair => a1 a2 a3", "the high one => a1 a2 a3", "the one closest to the table nearest the window => a1 a2"]
- ["Go to the table => b1 b2", "the big one => b1 b2", "the one next to the window => b1 b2", "the one closest to the window => b1"]
- ["Go to the chair on the table => a1 a2 a3"]
- ["Go to the window => w1"]
- ["Go to the bin => tc1"]
- ["Go to the red chair => a1 a2 a3"]
