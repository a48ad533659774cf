"""Camera models, projection models and rigid transforms (REP 103/105 frames)."""

from ambinav.geometry.camera import CameraIntrinsics, CameraMount, Pose2D, T_map_cam_from

__all__ = ["CameraIntrinsics", "CameraMount", "Pose2D", "T_map_cam_from"]
