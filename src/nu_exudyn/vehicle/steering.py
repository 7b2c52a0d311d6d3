"""Rack-and-pinion steering (Fig. 3.4, eq. 3.1; Tables A.5, A.7).

The rack slides on a prismatic joint along the chassis y axis. The steering compliance c, d of eq. 3.1
sits between the rack and a "pinion" body that carries the steering-wheel position: the data give c, d
referred to the rack (N/m, N s/m; see ``vehicle/bmw_e39.toml``), so the compliance is a 6-DOF
bushing that is stiff only along the rack axis. The pinion is held to the chassis by a joint: the
steering wheel is held (K&C rig: "steering locked") or, through the joint's offset, steered by an input
of steering-wheel angle delta_sw (rack travel r_p * delta_sw). Tie rods are massless ball-jointed rods.
"""
from dataclasses import dataclass

import numpy as np

RACK_AXIS = np.array([0.0, 1.0, 0.0])


@dataclass
class Rack:
    rack: int
    pinion: int
    hold: int
    coupling: int
    centre: np.ndarray
    pinion_radius_m: float

    def rack_travel_m(self, builder) -> float:
        """Rack displacement along +y from the design position [m]."""
        return float(builder.position(self.rack, self.centre)[1] - self.centre[1])


def build_rack(builder, chassis, steering, link_mass_kg, link_inertia_kgm2) -> Rack:
    c = np.array(steering.rack_centre_m, float)
    rack = builder.body("rack", steering.rack_mass_kg, steering.rack_inertia_kgm2, c)
    builder.prismatic(chassis, rack, c, RACK_AXIS)
    pinion = builder.body("pinion", link_mass_kg, link_inertia_kgm2, c)
    hold = builder.generic(chassis, pinion, c, [1, 1, 1, 1, 1, 1])
    K = np.zeros((6, 6))
    D = np.zeros((6, 6))
    K[1, 1] = steering.compliance_rate_rack_N_per_m
    D[1, 1] = steering.compliance_damping_rack_Ns_per_m
    coupling = builder.bushing(rack, pinion, c, K, D)
    return Rack(rack=rack, pinion=pinion, hold=hold, coupling=coupling, centre=c,
                pinion_radius_m=steering.pinion_radius_m)
