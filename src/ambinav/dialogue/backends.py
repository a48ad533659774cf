"""Imports every built-in resolver so that it registers its name."""

import ambinav.grounding.resolver  # noqa: F401  (map)
