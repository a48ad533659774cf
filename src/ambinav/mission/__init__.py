"""Missions (model.py), the SQLite scheduler with its crash rule (scheduler.py) and the executor
that turns a mission into a goal pose and a drive (execute.py).

    ambinav mission add chair7 --map out/map/objects.json --grid out/render/map.yaml --at "at 15:00"
    ambinav mission run --navigator sim --scene out/render/scene.json
"""
