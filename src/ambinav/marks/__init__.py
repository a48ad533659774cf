"""ambinav.marks."""
