"""McPherson strut front suspension template (thesis section 3.2, Figs. 3.3, 3.7; Table A.5).

Topology is code, numbers are data (``front`` of ``vehicle/bmw_e39.toml``, left-side hardpoints mirrored).
Frame: ISO 8855, origin at road level under the front-axle centre, x forward, y left, z up.

Per side:
- lower control arm (one rigid A-arm: front leg + rear leg welded at the ball joint): the 6-DOF rubber
  bushing at its front leg (``lca_front``), a universal joint at its rear leg (``lca_rear``; free about
  world x, the swing, and world z; locked about y), a ball joint to the hub (``ball_joint``);
- hub (knuckle with the strut tube), wheel on a revolute joint at ``wheel_centre``;
- strut rod: spherical joint to the chassis at ``strut_top``, prismatic joint to the hub along the strut
  axis ``strut_top -> strut_lower``; the spring (constant rate), lookup-table damper and anti-roll
  coupling act along that axis (:mod:`.strut`);
- tie rod: massless rod with ball joints between the rack (``tierod_inner``) and the hub (``tierod_outer``).
Given the arm, the hub is fixed by the ball joint (3), the strut (2) and the tie rod (1): one travel DOF
and one arm-yaw DOF held by the bushing per side, no redundant constraint (tests/vehicle).
"""
import numpy as np

from .build import universal_axes
from .corner import Corner, add_wheel
from .steering import build_rack
from .strut import StrutPair, LEFT, RIGHT

ARM_UNIVERSAL = (1, 1, 1, 0, 1, 0)     # free about the swing axis and the vertical: see lca_rear in the data



def build_mcpherson_corner(builder, chassis, front, wheel, rack, struts, side) -> Corner:
    hp = front.hardpoints
    P = {n: hp.side(n, side) for n in hp.names}
    bodies = front.bodies
    tag = "fl" if side > 0 else "fr"
    lca_cog = (P["lca_front"] + P["lca_rear"] + P["ball_joint"]) / 3.0
    lca = builder.body(f"{tag}_lca", bodies.link_mass_kg, bodies.link_inertia_kgm2, lca_cog)
    hub = builder.body(f"{tag}_hub", bodies.hub_mass_kg, bodies.hub_inertia_kgm2, P["wheel_centre"])
    rod = builder.body(f"{tag}_strut_rod", bodies.link_mass_kg, bodies.link_inertia_kgm2,
                       0.5 * (P["strut_top"] + P["strut_lower"]))
    axis = P["strut_top"] - P["strut_lower"]
    axis /= np.linalg.norm(axis)

    bushing = builder.bushing(chassis, lca, P["lca_front"], front.bushing.stiffness_matrix(),
                              front.bushing.damping_matrix())
    universal = builder.generic(chassis, lca, P["lca_rear"], ARM_UNIVERSAL,
                                universal_axes(P["lca_rear"], P["lca_front"]))
    ball = builder.spherical(lca, hub, P["ball_joint"])
    top = builder.spherical(chassis, rod, P["strut_top"])
    slide = builder.prismatic(rod, hub, P["strut_lower"], axis)
    tierod = builder.distance(rack.rack, P["tierod_inner"], hub, P["tierod_outer"])
    strut = struts.add(builder, side, chassis, P["strut_top"], hub, P["strut_lower"])
    w, spin, lock, contact = add_wheel(builder, hub, wheel, P["wheel_centre"], wheel.loaded_radius_m)
    return Corner(axle="front", side=side, hub=hub, wheel=w, spin_joint=spin, spin_lock=lock,
                  wheel_centre=P["wheel_centre"], contact_point=contact,
                  items={"lca": lca, "strut_rod": rod, "bushing": bushing, "universal": universal,
                         "ball_joint": ball, "strut_top": top, "strut_slide": slide, "tierod": tierod,
                         "strut": strut, "strut_axis": axis})


class McPhersonAxle:
    """Both McPherson corners, the rack-and-pinion steering and the strut springs/dampers/anti-roll."""

    axle = "front"

    def __init__(self, builder, chassis, vehicle, damper=None):
        front = vehicle.front
        self.builder = builder
        self.rack = build_rack(builder, chassis, vehicle.steering, front.bodies.link_mass_kg,
                               front.bodies.link_inertia_kgm2)
        self.struts = StrutPair(builder.mbs, front.springs.spring_rate_N_per_m,
                                front.springs.arb_rate_N_per_m, damper)
        self.corners = {s: build_mcpherson_corner(builder, chassis, front, vehicle.wheel, self.rack,
                                                  self.struts, s) for s in (LEFT, RIGHT)}
