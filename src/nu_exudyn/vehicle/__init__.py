"""Vehicle templates in Exudyn: topology is code, numbers come from ``vehicle/bmw_e39.toml``.

Frame: ISO 8855, origin at road level under the front-axle centre, x forward, y left, z up.
"""
from .build import Builder
from .corner import Corner, wheel_attitude
from .mcpherson import McPhersonAxle
from .steering import Rack, build_rack
from .strut import StrutPair, LEFT, RIGHT

__all__ = ["Builder", "Corner", "wheel_attitude", "McPhersonAxle", "Rack", "build_rack", "StrutPair",
           "LEFT", "RIGHT"]
