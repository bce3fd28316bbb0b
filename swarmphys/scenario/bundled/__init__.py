"""Scenario files that ship with swarmphys (the default is rect-25x20)."""
