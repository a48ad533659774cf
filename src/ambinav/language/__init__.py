"""ambinav.language."""
