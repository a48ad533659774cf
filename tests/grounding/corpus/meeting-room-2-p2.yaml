# Meeting room II seen from p2: the robot stands at the north wall looking south, so its left
# is east (toward the door side).
map: meeting-room-2.json
viewpoint: p2
dialogues:
- ["Go to the chair on the left => s10"]
- ["Go to the high chair on the right => s7"]
- ["Go to the chair closest to you => s3 s4", "the one on the left => s4"]
- ["Go to the chair in front of the white table => s3 s4", "the one on the right => s3"]
- ["Go to the chair behind the white table => s7"]
- ["Please go to the chair. => @chair", "Hmm, I mean a high chair. => s7 s10", "the one on the left => s10"]
