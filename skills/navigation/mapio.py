"""ROS ``map_server`` map files (PGM/PNG image + YAML): the reader and writer live with the
robot's localiser (:mod:`robots.localisation.maps`), so the simulator's backend reads maps
without importing the skills; re-exported here for the navigation modules and users that import
them from this package."""

from robots.localisation.maps import MAP, MODES, load_map, save_map

__all__ = ["MAP", "MODES", "load_map", "save_map"]
