"""The operator console (FastAPI) and the demo."""
