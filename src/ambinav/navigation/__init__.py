"""Where to go and how: goal poses (goal.py), costmaps (costmap.py), A* (planner.py), navigators
registered by name in base.py (``sim`` in sim.py; ``ros2``, ``ros1`` over rosbridge and
``ros2-native`` through rclpy in ros/), and sweep capture on a real robot (capture.py).

    from ambinav.navigation.base import make_navigator
    nav = make_navigator("sim", scene="out/render/scene.json", grid="out/render/map.yaml")
"""
