"""Imports every built-in resolver so that it registers its name."""
