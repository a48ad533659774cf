"""ROS adapters: pure message conversions (convert.py), rosbridge navigators (rosbridge.py, no
ROS install needed), rclpy (native.py, the optional ``ros2`` extra) and sweep capture."""
