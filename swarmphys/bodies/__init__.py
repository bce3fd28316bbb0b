"""Body kinds that live in the world: disc robots for coverage, front-wheeled cars for dispatch."""

from .car import Car, CarState, FrontWheeledCar
from .disc import DiscRobot

__all__ = ["Car", "CarState", "DiscRobot", "FrontWheeledCar"]
