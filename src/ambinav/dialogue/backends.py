"""Imports every built-in resolver so that it registers its name."""

import ambinav.grounding.resolver  # noqa: F401  (map)
import ambinav.vlm.resolver  # noqa: F401  (vlm, hybrid)
