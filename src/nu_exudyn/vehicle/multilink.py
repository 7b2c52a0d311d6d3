"""Integral multilink rear suspension template (thesis section 3.3, Figs. 3.11-3.13; Table A.6).

Topology is code, numbers are data (``rear`` of ``vehicle/bmw_e39.toml``, left-side hardpoints mirrored).
Frame: ISO 8855, origin at road level under the front-axle centre, x forward, y left, z up.

Per side:
- lower wishbone: the 6-DOF rubber bushing at ``lca_front_inner``, a universal joint at ``lca_rear_inner``
  (free about the arm's swing axis and the vertical), a ball joint to the hub at ``lca_outer_rear``. The
  text (p. 30: "A bushing is used on the front rod of the lower wishbone") against Table A.6's labels
  ("Universal" at the front point Cs1, "Bushing" at the rear point Cs6): an INTERPRETATION, the text wins
  (the table's link labels are swapped too, see the data file). It decides the braking toe: the arm then
  yaws about its REAR pivot, so the ball joint (outer rear) moves straight back and the inclined leading
  link pulls the hub's front inwards, toe-in under braking as section 3.2 wants (with the table's labels
  the ball joint moves inwards and the wheel toes out);
- integral link: massless rod with ball joints from the wishbone (``lca_outer_front``) to the hub
  (``integral_link_upper``), the torsionally stiff support of braking (section 3.3);
- rear link and leading link: massless rods, ball-jointed at the hub, whose chassis ends have the extra
  compliant DOFs of Table A.7 (rear link x, y, z; leading link y). A massless two-force rod on a
  compliant mount is a spring along the rod with rate 1 / (e' C e) (e the rod direction, C the mount's
  compliance matrix), so each is one spring-damper (exact for small mount deflection). The other reading
  (the mount's custom joint also holds the rod's rotations, so the hub point sits on a three-axis
  spring) was tried: the K&C quantities moved by 1-3 %, the rear link's x and z rates being far below
  the axial rates that matter;
- the strut as in Table A.6: lower tube on a revolute joint at the hub (``damper_lower``; axis world y, an
  INTERPRETATION: the table gives no axis, and y lets the strut tilt fore-aft with the wheel travel;
  with an x axis, or one square to the strut and x, the tabled geometry has no static equilibrium on
  the K&C rig: the hub is then nearly a mechanism, 2.4 mrad of toe per mm of travel),
  prismatic joint to the upper part, spherical joint to the chassis (``damper_top``). It takes one hub
  rotation (the strut must stay square to the revolute axis). With the bushing and both link mounts
  rigid the corner is then locked (arm swing 1 + hub rotations 3 - integral link, strut, leading and
  rear link 4 = 0), as the thesis says ("without the use of bushings or stiffnesses the whole rear
  suspension is infinitely stiff", p. 31): the wheel travels by straining the soft rear-link mount
  (50 N/mm) a little, which is why that rate shows in the bounce rate. Spring and lookup-table damper
  act along the strut, with the anti-roll coupling of :mod:`.strut`;
- wheel on a revolute joint at ``wheel_centre``.
Per corner: arm swing, arm yaw (the bushing) and one hub rotation (the link springs): 3 DOF.
"""
import numpy as np

from .build import universal_axes
from .corner import Corner, add_wheel
from .strut import StrutPair, LEFT, RIGHT

ARM_UNIVERSAL = (1, 1, 1, 0, 1, 0)
STRUT_REVOLUTE_AXIS = np.array([0.0, 1.0, 0.0])


def link_rates(mount, inner, outer):
    """Axial rate [N/m] and damping [N s/m] of a rigid rod on a compliant mount (see module doc)."""
    e = outer - inner
    e = e / np.linalg.norm(e)
    C, D = mount.compliance_matrix(), mount.damping_matrix()
    c = float(e @ C @ e)
    # the mount's damping acts through the same deflections: their time constants d/k = D C,
    # weighted by each axis's share of the compliance
    tau = float(sum(e[i] ** 2 * C[i, i] * (D[i, i] * C[i, i]) for i in range(3))) / c
    return 1.0 / c, tau / c


def build_multilink_corner(builder, chassis, rear, wheel, struts, side) -> Corner:
    hp = rear.hardpoints
    P = {n: hp.side(n, side) for n in hp.names}
    bodies = rear.bodies
    tag = "rl" if side > 0 else "rr"
    arm_points = ("lca_front_inner", "lca_rear_inner", "lca_outer_front", "lca_outer_rear")
    lca = builder.body(f"{tag}_lca", bodies.lca_mass_kg, bodies.link_inertia_kgm2,
                       sum(P[n] for n in arm_points) / 4.0)
    hub = builder.body(f"{tag}_hub", bodies.hub_mass_kg, bodies.hub_inertia_kgm2, P["wheel_centre"])
    items = {"lca": lca}
    items["universal"] = builder.generic(chassis, lca, P["lca_rear_inner"], ARM_UNIVERSAL,
                                         universal_axes(P["lca_rear_inner"], P["lca_front_inner"]))
    items["bushing"] = builder.bushing(chassis, lca, P["lca_front_inner"], rear.bushing.stiffness_matrix(),
                                       rear.bushing.damping_matrix())
    items["ball_joint"] = builder.spherical(lca, hub, P["lca_outer_rear"])
    items["integral_link"] = builder.distance(lca, P["lca_outer_front"], hub, P["integral_link_upper"])
    for name, mount in (("rear_link", rear.rear_link_mount), ("leading_link", rear.leading_link_mount)):
        inner, outer = P[f"{name}_inner"], P[f"{name}_outer"]
        k, d = link_rates(mount, inner, outer)
        items[name] = builder.spring_damper(chassis, inner, hub, outer, stiffness=k, damping=d)
        items[f"{name}_rate_N_per_m"] = k
    axis = P["damper_top"] - P["damper_lower"]
    axis /= np.linalg.norm(axis)
    lower = builder.body(f"{tag}_damper_lower", bodies.link_mass_kg, bodies.link_inertia_kgm2, P["damper_lower"])
    upper = builder.body(f"{tag}_damper_upper", bodies.link_mass_kg, bodies.link_inertia_kgm2, P["damper_top"])
    items["damper_revolute"] = builder.revolute(hub, lower, P["damper_lower"], STRUT_REVOLUTE_AXIS)
    items["damper_slide"] = builder.prismatic(lower, upper, P["damper_top"], axis)
    items["damper_top"] = builder.spherical(chassis, upper, P["damper_top"])
    items["strut"] = struts.add(builder, side, chassis, P["damper_top"], hub, P["damper_lower"])
    w, spin, lock, contact = add_wheel(builder, hub, wheel, P["wheel_centre"], wheel.loaded_radius_m)
    return Corner(axle="rear", side=side, hub=hub, wheel=w, spin_joint=spin, spin_lock=lock,
                  wheel_centre=P["wheel_centre"], contact_point=contact, items=items)


class MultilinkAxle:
    """Both integral-multilink corners and the strut springs/dampers/anti-roll."""

    axle = "rear"
    rack = None

    def __init__(self, builder, chassis, vehicle, damper=None):
        rear = vehicle.rear
        self.builder = builder
        self.struts = StrutPair(builder.mbs, rear.springs.spring_rate_N_per_m, rear.springs.arb_rate_N_per_m,
                                damper)
        self.corners = {s: build_multilink_corner(builder, chassis, rear, vehicle.wheel, self.struts, s)
                        for s in (LEFT, RIGHT)}
