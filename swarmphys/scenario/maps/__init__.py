"""ROS `map_server` occupancy maps (an image plus a YAML file) turned into scenario floors.

`read` reads the map the map_server way, `floorplan` keeps the free region holding the base
station and traces it as a polygon, `polygons` simplifies it with every narrow passage kept
open (`passability` checks that), `report` says what the import made, and `importer` makes the
validated Scenario.
"""

from swarmphys.scenario.maps.floorplan import polygonise
from swarmphys.scenario.maps.importer import (
    DEFAULT_RADIUS,
    DEFAULT_VISIBILITY,
    MapImport,
    import_map,
    load_map,
)
from swarmphys.scenario.maps.read import MAP_KEYS, MODES, OccupancyMap, is_map_file, read_map
from swarmphys.scenario.maps.report import MapReport

__all__ = [
    "DEFAULT_RADIUS",
    "DEFAULT_VISIBILITY",
    "MAP_KEYS",
    "MODES",
    "MapImport",
    "MapReport",
    "OccupancyMap",
    "import_map",
    "is_map_file",
    "load_map",
    "polygonise",
    "read_map",
]
