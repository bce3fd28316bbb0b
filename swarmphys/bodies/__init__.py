"""Body kinds that live in the world: disc robots for coverage (and, later, front-wheeled cars)."""

from .disc import DiscRobot

__all__ = ["DiscRobot"]
