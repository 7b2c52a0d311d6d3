"""What every suspension corner shares: the wheel on its hub and the wheel-attitude measures.

Angles follow the K&C conventions: toe-in positive (the wheel's front turned towards the car's centre
line), camber positive with the wheel top leaning outwards, steer angle positive to the left (about +z).
"""
from dataclasses import dataclass, field
import math

import numpy as np

SPIN_AXIS = np.array([0.0, 1.0, 0.0])


@dataclass
class Corner:
    axle: str                      # front | rear
    side: int                      # +1 left, -1 right
    hub: int
    wheel: int
    spin_joint: int
    spin_lock: int                 # joint that brakes the wheel (K&C, SolveStatic); deactivate to roll
    wheel_centre: np.ndarray       # design position, world [m]
    contact_point: np.ndarray      # design position of the contact patch, world [m]
    items: dict = field(default_factory=dict)    # the template's other bodies and joints by name

    @property
    def name(self) -> str:
        return f"{self.axle[0]}{'l' if self.side > 0 else 'r'}"


def add_wheel(builder, hub, wheel, wheel_centre, loaded_radius_m):
    """Wheel body (rim + tyre) on a revolute joint about the hub's y axis, plus a spin lock."""
    wc = np.asarray(wheel_centre, float)
    body = builder.body(f"wheel_{hub}", wheel.mass_kg, (wheel.rim_Ixx_kgm2, wheel.rim_Iyy_kgm2, wheel.rim_Ixx_kgm2), wc)
    spin = builder.revolute(hub, body, wc, SPIN_AXIS)
    lock = builder.generic(hub, body, wc, [0, 0, 0, 0, 1, 0])
    contact = wc - np.array([0.0, 0.0, loaded_radius_m])
    return body, spin, lock, contact


def wheel_attitude(builder, corner: Corner) -> dict:
    """Toe-in, camber and steer angle [rad] of the hub now (0 at the design position by construction)."""
    R = builder.rotation(corner.hub)
    f, a = R[:, 0], R[:, 1]
    steer = math.atan2(f[1], f[0])
    return {"steer_rad": steer, "toe_in_rad": -corner.side * steer,
            "camber_rad": math.asin(max(-1.0, min(1.0, -corner.side * a[2])))}
