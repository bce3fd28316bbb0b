"""Body kinds that live in the world: disc robots for coverage, front-wheeled cars for dispatch."""

from swarmphys.bodies.car import Car, CarState, FrontWheeledCar
from swarmphys.bodies.disc import DiscRobot

__all__ = ["Car", "CarState", "DiscRobot", "FrontWheeledCar"]
