"""Writes the hand-laid maps of the test corpus (positions chosen by hand, listed here)."""
import json
import math

OUT = str(__import__("pathlib").Path(__file__).parent) + "/"
def o(i, cat, x, y, sx, sy, sz, z0=0.0, color=None, yaw=0.0, front=None, **attrs):
    d = {"id": i, "category": cat, "center": [x, y, round(z0 + sz / 2, 3)], "size": [sx, sy, sz], "yaw": yaw,
         "front": front, "color": color, "attributes": attrs}
    return d
def save(name, objs, points):
    json.dump({"frame": "map", "snapshot_points": [{"id": f"p{k+1}", "pose": p} for k, p in enumerate(points)],
               "objects": objs}, open(OUT + name, "w"), indent=1)
N, S, E, W = math.pi/2, -math.pi/2, 0.0, math.pi
# meeting-room-1: 8 x 6.5 m, viewer at the south wall looking north (left = west)
m = [o("table1", "table", 4, 3.5, 3.0, 1.2, 0.75, color="brown"),
     o("c1", "chair", 3, 4.5, .5, .5, .9, color="black", front=S), o("c2", "chair", 4, 4.5, .5, .5, .9, color="red", front=S),
     o("c3", "chair", 5, 4.5, .5, .5, .9, color="black", front=S), o("c4", "chair", 3, 2.5, .5, .5, .9, color="black", front=N),
     o("c5", "chair", 4, 2.5, .5, .5, .9, color="red", front=N), o("c6", "chair", 5, 2.5, .5, .5, .9, color="black", front=N),
     o("c7", "chair", 2.0, 3.5, .5, .5, .9, color="black", front=E), o("c8", "chair", 6.0, 3.5, .5, .5, 1.2, color="black", front=W),
     o("c9", "chair", 7.3, 2.0, .5, .5, 1.2, color="white", front=W), o("c10", "chair", 0.6, 4.2, .5, .5, .9, color="blue", front=E),
     o("c11", "chair", 7.0, 5.5, .5, .5, .9, color="beige", front=S),
     o("window1", "window", 0.05, 3.5, 0.1, 2.0, 1.2, z0=0.9), o("door1", "door", 7.95, 1.0, 0.1, 0.9, 2.0, front=W),
     o("whiteboard1", "whiteboard", 4, 6.45, 2.0, 0.05, 1.2, z0=0.8, color="white", front=S),
     o("sofa1", "sofa", 1.2, 0.9, 2.0, 0.9, 0.8, color="gray", front=N), o("ctable1", "coffee table", 1.2, 2.0, 1.0, 0.6, 0.45, color="brown"),
     o("cabinet1", "cabinet", 7.6, 5.8, 0.6, 1.0, 1.0, color="white"),
     o("laptop1", "laptop", 3.0, 3.6, .3, .2, .02, z0=.75, color="gray"), o("laptop2", "laptop", 5.0, 3.4, .3, .2, .02, z0=.75, color="black"),
     o("cup1", "cup", 1.2, 2.0, .1, .1, .1, z0=.45, color="white"), o("umbrella1", "umbrella", 7.5, 0.4, .3, .3, 1.0, color="black"),
     o("plant1", "potted plant", 0.4, 6.1, .4, .4, 1.0, color="green")]
save("meeting-room-1.json", m, [[4.0, 0.5, N]])
# office: 15 x 10 m; four desks in a 2 x 2 block, a chair at each, 4 chairs by the windows wall, viewer in the south-west corner looking east (left = north)
f = []
desks = {"desk1": (4, 3), "desk2": (8, 3), "desk3": (4, 7), "desk4": (8, 7)}
for k, (x, y) in desks.items():
    f.append(o(k, "desk", x, y, 1.6, 0.8, 0.75, color="white"))
f += [o("oc1", "office chair", 4, 2.2, .6, .6, 1.0, color="black", front=N), o("oc2", "office chair", 8, 2.2, .6, .6, 1.0, color="black", front=N),
      o("oc3", "office chair", 4, 7.8, .6, .6, 1.0, color="blue", front=S), o("oc4", "office chair", 8, 7.8, .6, .6, 1.3, color="black", front=S),
      o("ch1", "chair", 12, 1.0, .5, .5, .9, color="red", front=N), o("ch2", "chair", 12, 3.0, .5, .5, .9, color="red", front=S),
      o("ch3", "chair", 14.4, 5.0, .5, .5, .9, color="gray", front=W), o("ch4", "chair", 14.4, 6.0, .5, .5, .9, color="gray", front=W),
      o("ch5", "chair", 14.4, 7.0, .5, .5, .9, color="gray", front=W), o("ch6", "chair", 1.0, 9.3, .5, .5, .9, color="green", front=S),
      o("ch7", "chair", 6, 5, .5, .5, .9, color="black", front=E), o("ch8", "chair", 10.5, 9.3, .5, .5, .9, color="red", front=S),
      o("rtable1", "table", 12, 2.0, 1.0, 1.0, 0.75, color="white", shape="round")]
f += [o(f"win{k+1}", "window", 2 + 3 * k, 9.95, 1.5, 0.1, 1.2, z0=0.9) for k in range(5)]
f += [o("cab1", "cabinet", 14.6, 9.0, 0.8, 1.2, 1.8, color="gray"),
      o("wb1", "whiteboard", 0.05, 5.0, 0.05, 2.0, 1.2, z0=.8, front=E, color="white"),
      o("wb2", "whiteboard", 7.0, 0.05, 2.0, 0.05, 1.2, z0=.8, front=N, color="white"),
      o("wb3", "whiteboard", 14.95, 3.0, 0.05, 1.5, 1.2, z0=.8, front=W, color="white"),
      o("wb4", "whiteboard", 11.0, 0.05, 1.5, 0.05, 1.2, z0=.8, front=N, color="white"),
      o("mon1", "monitor", 4, 3.1, .6, .2, .4, z0=.75, color="black"), o("mon2", "monitor", 8, 3.1, .6, .2, .4, z0=.75, color="black"),
      o("tv1", "tv", 14.9, 6.0, .1, 1.2, .7, z0=1.0, color="black", front=W),
      o("bin1", "trash can", 5.2, 3.0, .35, .35, .6, color="gray"), o("bin2", "trash can", 0.5, 0.5, .35, .35, .6, color="blue"),
      o("plant1", "potted plant", 14.5, 0.5, .5, .5, 1.2), o("door1", "door", 0.05, 1.5, 0.1, 1.0, 2.1, front=E)]
save("office.json", f, [[0.8, 0.8, 0.0]])
# meeting-room-2: 5 x 4 m, three tables in a row along x, chairs on both sides; three viewpoints
r = [o("t1", "table", 1.0, 2.0, 1.2, 0.8, 0.75, color="brown"), o("t2", "table", 2.5, 2.0, 1.2, 0.8, 0.75, color="white"),
     o("t3", "table", 4.0, 2.0, 1.2, 0.8, 0.75, color="brown")]
ids = 0
for x in (0.75, 1.25, 2.25, 2.75, 3.75):
    ids += 1
    r.append(o(f"s{ids}", "chair", x, 2.8, .45, .45, .85, color="black", front=S))
for x in (1.0, 2.5, 3.75, 4.25):
    ids += 1
    r.append(o(f"s{ids}", "chair", x, 1.2, .45, .45, .85 if x != 2.5 else 1.15, color="black" if x != 4.25 else "orange", front=N))
ids += 1
r.append(o(f"s{ids}", "chair", 4.4, 3.6, .5, .5, 1.15, color="black", front=S))
r += [o("door1", "door", 4.95, 0.6, 0.1, 0.9, 2.0, front=W), o("window1", "window", 0.05, 2.0, 0.1, 1.5, 1.2, z0=.9),
      o("bottle1", "bottle", 2.5, 2.0, .08, .08, .25, z0=.75, color="green"), o("bag1", "backpack", 0.3, 0.4, .35, .25, .45, color="red")]
save("meeting-room-2.json", r, [[2.5, 0.2, N], [2.5, 3.9, S], [0.2, 3.8, -0.5]])
# classroom: 4 rows x 5 columns of desks with a chair behind each; whiteboards at the front (north wall); viewer at the back looking north
c = []
for row in range(4):
    for col in range(5):
        x, y = 1.5 + 1.5 * col, 6.0 - 1.4 * row
        c.append(o(f"d{row+1}{col+1}", "desk", x, y, 1.0, 0.5, 0.72, color="white"))
        c.append(o(f"k{row+1}{col+1}", "chair", x, y - 0.55, .42, .42, .82, color="blue" if col != 4 else "orange", front=N))
c += [o("wbL", "whiteboard", 2.5, 7.95, 3.0, 0.05, 1.2, z0=.9, front=S, color="white"),
      o("wbR", "whiteboard", 6.5, 7.95, 3.0, 0.05, 1.2, z0=.9, front=S, color="green"),
      o("podium1", "podium", 8.8, 7.0, .6, .5, 1.1, color="brown"), o("door1", "door", 9.45, 1.0, 0.1, 1.0, 2.1, front=W),
      o("bin1", "trash can", 0.6, 0.9, .35, .35, .6, color="gray"), o("tchair", "chair", 8.8, 6.3, .5, .5, 1.1, color="black", front=N)]
save("classroom.json", c, [[4.5, 0.3, N]])
# cafeteria: 3 x 4 grid of square tables with four chairs each; bar stools along a counter on the east side
k = []
for i in range(3):
    for j in range(4):
        x, y = 2.0 + 3.0 * j, 2.0 + 3.0 * i
        tid = f"T{i+1}{j+1}"
        k.append(o(tid, "table", x, y, 1.0, 1.0, 0.75, color="white" if (i + j) % 2 == 0 else "brown"))
        for s_, (dx, dy, fr) in enumerate(((0, 0.8, S), (0, -0.8, N), (0.8, 0, W), (-0.8, 0, E))):
            k.append(o(f"C{i+1}{j+1}{'nsew'[s_]}", "chair", x + dx, y + dy, .45, .45, .85, color="red" if i == 1 else "black", front=fr))
k += [o("counter1", "counter", 13.8, 5.0, 0.8, 6.0, 1.05, color="gray")]
k += [o(f"B{m+1}", "bar stool", 13.0, 2.5 + 1.0 * m, .4, .4, .75, color="black") for m in range(6)]
k += [o("vend1", "vending machine", 0.5, 9.5, 0.9, 0.8, 1.8, color="red"), o("door1", "door", 0.05, 5.0, 0.1, 1.6, 2.1, front=E),
      o("bin1", "trash can", 13.0, 9.5, .4, .4, .7, color="gray"), o("plant1", "potted plant", 7.0, 9.6, .5, .5, 1.3)]
save("cafeteria.json", k, [[7.0, 0.2, N], [0.4, 9.0, -0.6], [12.5, 0.3, 2.3], [7.0, 9.8, S]])
# living room (own): sofa/couch, tv screen, bin, lamps, shelves; no viewpoint given for p2 tests
lv = [o("sofa1", "sofa", 2.0, 1.0, 2.2, 0.9, 0.85, color="gray", front=N), o("sofa2", "sofa", 4.5, 3.0, 0.9, 1.8, 0.85, color="brown", front=W),
      o("tv1", "tv", 2.0, 4.9, 1.2, 0.1, 0.7, z0=0.6, color="black", front=S), o("ctable", "coffee table", 2.0, 2.5, 1.0, 0.6, 0.4, color="brown"),
      o("arm1", "armchair", 0.6, 2.8, .8, .8, .9, color="green", front=E), o("lamp1", "floor lamp", 0.4, 4.6, .3, .3, 1.6, color="white"),
      o("lamp2", "floor lamp", 4.6, 0.5, .3, .3, 1.6, color="black"), o("bin1", "trash can", 3.6, 0.4, .3, .3, .5, color="gray"),
      o("shelf1", "bookshelf", 4.8, 4.8, .4, 1.0, 1.8, color="white"), o("cup1", "cup", 1.8, 2.5, .1, .1, .1, z0=.4, color="red"),
      o("cup2", "cup", 2.3, 2.6, .1, .1, .1, z0=.4, color="white"), o("cup3", "cup", 4.8, 4.8, .1, .1, .1, z0=1.8, color="blue"),
      o("rug1", "rug", 2.0, 2.5, 2.5, 1.8, 0.01, color="beige"), o("cushion1", "cushion", 1.5, 1.0, .4, .4, .15, z0=.45, color="yellow"),
      o("blind1", "blind", 0.05, 1.0, 0.05, 1.2, 1.4, z0=0.8, color="white"), o("plant1", "potted plant", 4.6, 2.0, .4, .4, .9)]
save("living-room.json", lv, [[2.0, 0.1, N]])
# flat (own): an external dataset with only id / category / center, no sizes, no viewpoint
fl = [{"id": "a1", "category": "chair", "center": [1, 1]}, {"id": "a2", "category": "chair", "center": [3, 1]},
      {"id": "a3", "category": "chair", "center": [6, 4]}, {"id": "b1", "category": "table", "center": [2, 1.5]},
      {"id": "b2", "category": "table", "center": [6, 5]}, {"id": "w1", "category": "window", "center": [0, 3]},
      {"id": "tc1", "category": "trash can", "center": [7, 0]}]
json.dump({"objects": fl}, open(OUT + "flat.json", "w"), indent=1)
