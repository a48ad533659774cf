"""ambinav.dialogue."""
