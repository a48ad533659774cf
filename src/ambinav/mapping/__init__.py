"""Level-1 mapping: sweeps, detection to ObjectMap, fusion, occupancy maps, error analysis."""
