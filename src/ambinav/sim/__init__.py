"""MuJoCo simulator: scene specs, world building, rendering, LiDAR, scene generation."""
