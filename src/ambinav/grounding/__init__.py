"""The offline map resolver and candidate tracking."""
