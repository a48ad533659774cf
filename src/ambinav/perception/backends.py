"""Imports every built-in perception backend so that it registers its name."""
