"""ambinav.perception."""
