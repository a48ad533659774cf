"""ambinav.vlm."""
