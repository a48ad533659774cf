# Cafeteria: a 3 x 4 grid of square tables (white and brown like a chessboard), four chairs at
# each (the middle row's chairs red), six bar stools along the counter on the east side. The
# robot (p1) stands at the south wall looking north: its left is west.
map: cafeteria.json
dialogues:
- ["Go to the bar stool => @bar_stool", "the one closest to the trash can => B6"]
- ["Go to the stool => @bar_stool", "the one on the left => B6"]
- ["Go to the stool in the middle => B3 B4"]
- ["Go to the third stool from the left => B4"]
- ["Go to the table closest to the door => T21"]
- ["Go to the chair closest to the door => C21w"]
- ["Go to the red chairs => C21n C21s C21e C21w C22n C22s C22e C22w C23n C23s C23e C23w C24n C24s C24e C24w"]
- ["Go to the brown table closest to you => T12"]
- ["Go to the white table closest to you => T13"]
- ["Go to the table on the left => T11"]
- ["Go to the vending machine => vend1"]
- ["Go to the chair next to T22 facing the counter => C22w"]
- ["Go to the chair between T21 and T22 => C21e C22w", "the one closer to the door => C21e"]
- ["Find the chair closest to the vending machine => C31n C31w", "It also needs to be the closest to the door => C31w"]
- ["Go to the counter => counter1"]
- ["Go to the plant => plant1"]
- ["Go to the trash can => bin1"]
- ["Go to the table => @table", "the brown one closest to the counter => T14 T34"]
- ["Go to the chair at T13 => C13n C13s C13e C13w", "the one facing the door => C13e"]
- ["Go to the chair => @chair", "a red one => C21n C21s C21e C21w C22n C22s C22e C22w C23n C23s C23e C23w C24n C24s C24e C24w", "the one at T24 => C24n C24s C24e C24w", "the one closest to the counter => C24e"]
# trailing superlatives: on the target when that leaves a smaller set; on the anchor for a plural
# target or after "that is"
- ["Go to the stool next to the counter closest to you => B1", "the other one => B2 B3 B4 B5 B6"]
- ["Go to the stool closest to you next to the counter => B1"]
- ["Go to the chair next to the white table closest to you => C13s", "the one closest to you => C13s"]
- ["Go to the chair by the table that is closest to the door => C21n C21s C21e C21w", "the one facing away from the door => C21w"]
- ["Go to the chairs at the table closest to the door => C21n C21s C21e C21w", "the ones facing away from the door => C21w"]
# many look-alikes: by the table each stands at; a row's end along the counter
- ["Go to the red chair => C21n C21s C21e C21w C22n C22s C22e C22w C23n C23s C23e C23w C24n C24s C24e C24w", "one by T22 => C22n C22s C22e C22w", "the one facing the door => C22e"]
- ["the stool at the end of the counter => B1 B6", "the one on the left => B6"]
