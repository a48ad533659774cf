"""ambinav.navigation."""
