"""Missions, scheduler and persistence."""
