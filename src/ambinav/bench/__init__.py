"""VisDia benchmark: datasets, metrics, runners, reports."""
