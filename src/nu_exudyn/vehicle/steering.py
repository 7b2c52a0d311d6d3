"""Rack-and-pinion steering (Fig. 3.4, eq. 3.1; Tables A.5, A.7).

Frame: ISO 8855 (x forward, y left, z up). Bodies and joints, all relative to the chassis:

- rack: prismatic joint along the chassis y axis at ``rack_centre_m``; tie rods (built by the McPherson
  template) are massless ball-jointed rods to the hubs;
- steering wheel: a rigid body on a revolute joint about the steering column, inertia J_sw of eq. 3.1
  (Table A.7) about it. The column's direction is not tabled: it is taken along -x (a wheel turned to
  the left, counter-clockwise for the driver, is a positive delta_sw), its tilt ignored, and the wheel
  sits at the rack centre (only its rotation about the column enters eq. 3.1);
- pinion: a rigid body on a revolute joint about the same axis, geared to the rack: rack travel =
  r_p * delta_p (``ObjectConnectorCoordinate`` between the rack's travel and the pinion's angle, both
  measured relative to the chassis, so the gear holds on a moving car);
- the compliance of eq. 3.1 between them: a torsional spring-damper c (delta_sw - delta_p) +
  d (d/dt)(delta_sw - delta_p). The data give c, d referred to the rack (``vehicle/bmw_e39.toml``
  explains why), so c = k_rack r_p^2 and d = d_rack r_p^2;
- the hold: a coordinate constraint delta_sw = offset. The K&C rig keeps it at 0 ("steering locked"),
  :meth:`Rack.steer` makes the offset a function of time (a manoeuvre's steering-wheel angle),
  :meth:`Rack.release` deactivates it (free steering wheel: eq. 3.1 with no driver torque).
The pinion carries a tiny numerical inertia: it adds I_p / r_p^2 to the rack's mass.

Outputs (issue 17, :meth:`Rack.outputs`): the steering wheel's rotational acceleration relative to the
chassis about the column [rad/s^2] (zero while the hold holds it: a shake needs the released wheel), the
torque in the compliance c, d [N m] (what the driver's hands hold, eq. 3.1), and the rack force: the tie
rods' force on the rack along the rack axis [N] (+y, to the left), from the rack's equation of motion
m_rack a = F_tierods + F_pinion with the pinion's force F_pinion = -(compliance torque) / r_p
(massless pinion), so no constraint reaction (whose sign Exudyn flips between static and dynamic solves)
is read. Eq. 3.1's F_rack is this force.
"""
from dataclasses import dataclass, field

import exudyn as exu
import numpy as np
from exudyn.itemInterface import (MarkerBodiesRelativeRotationCoordinate, MarkerBodiesRelativeTranslationCoordinate,
                                  MarkerNodeCoordinate, NodeGenericData, NodePointGround, ObjectConnectorCoordinate,
                                  ObjectConnectorCoordinateSpringDamper)

RACK_AXIS = np.array([0.0, 1.0, 0.0])
COLUMN_AXIS = np.array([-1.0, 0.0, 0.0])
_ROT, _ACC = exu.OutputVariableType.RotationMatrix, exu.OutputVariableType.Acceleration
_ALPHA = exu.OutputVariableType.AngularAcceleration
PINION_INERTIA_KGM2 = 1e-7          # numerical floor: 2 g at the rack (1e-7 / 0.0068^2)


@dataclass
class Rack:
    mbs: object
    rack: int
    steering_wheel: int
    pinion: int
    hold: int                 # delta_sw = offset (coordinate constraint)
    gear: int                 # rack travel = r_p delta_p
    coupling: int             # c, d of eq. 3.1
    centre: np.ndarray
    pinion_radius_m: float
    markers: dict = field(default_factory=dict)
    _rack_mass_kg: float = None

    def rack_travel_m(self, builder) -> float:
        """Rack displacement along +y relative to the chassis [m] (= r_p delta_p)."""
        return self.pinion_radius_m * self.pinion_angle_rad()

    def _angle(self, marker) -> float:
        return float(self.mbs.GetMarkerOutput(marker, exu.OutputVariableType.Coordinates)[0])

    def steering_wheel_angle_rad(self) -> float:
        return self._angle(self.markers["steering_wheel"])

    def pinion_angle_rad(self) -> float:
        return self._angle(self.markers["pinion"])

    def hold_at(self, angle_rad: float):
        """Steering wheel held at a fixed angle [rad] (statics: K&C, Ackermann curve)."""
        self.mbs.SetObjectParameter(self.hold, "offsetUserFunction", 0)
        self.mbs.SetObjectParameter(self.hold, "offset", float(angle_rad))
        self.mbs.SetObjectParameter(self.hold, "activeConnector", True)

    def steer(self, delta_sw):
        """Steering-wheel angle delta_sw(t) [rad] from a Python callable of time [s], through the hold."""
        def offset(mbs, t, item, offset0):
            return float(delta_sw(t))
        self.mbs.SetObjectParameter(self.hold, "offsetUserFunction", offset)
        self.mbs.SetObjectParameter(self.hold, "activeConnector", True)

    def outputs(self, builder, chassis) -> tuple:
        """(steering-wheel rotational acceleration relative to the chassis about the column [rad/s^2],
        compliance torque on the steering wheel [N m], rack force [N]) now (module docstring)."""
        mbs = self.mbs
        n_ch = builder.node(chassis)
        R = np.asarray(mbs.GetNodeOutput(n_ch, _ROT)).reshape(3, 3)
        alpha_ch = np.asarray(mbs.GetNodeOutput(n_ch, _ALPHA))
        alpha_sw = np.asarray(mbs.GetNodeOutput(builder.node(self.steering_wheel), _ALPHA))
        # the relative rate is along the column, so the column's own turning adds nothing to its derivative
        acc = float((alpha_sw - alpha_ch) @ (R @ COLUMN_AXIS))
        # Exudyn's coordinate spring force: k (q_sw - q_p) + d (q_sw' - q_p'), +f on the pinion (marker 0)
        torque_on_pinion = float(mbs.GetObjectOutput(self.coupling, exu.OutputVariableType.Force))
        a_rack = float(np.asarray(mbs.GetNodeOutput(builder.node(self.rack), _ACC)) @ (R @ RACK_AXIS))
        if self._rack_mass_kg is None:
            self._rack_mass_kg = float(mbs.GetObjectParameter(self.rack, "mass"))
        # the pinion pushes the rack with torque_on_pinion / r_p (the gear's virtual work, massless pinion)
        rack_force = self._rack_mass_kg * a_rack - torque_on_pinion / self.pinion_radius_m
        return acc, -torque_on_pinion, rack_force

    def release(self):
        """Free steering wheel: the hold is switched off; the wheel turns with its inertia and eq. 3.1."""
        self.mbs.SetObjectParameter(self.hold, "activeConnector", False)


def steering_wheel_mode_hz(steering) -> float:
    """The steering system's own mode [Hz], estimated: the steering wheel J_sw on the compliance c of
    eq. 3.1 with the rack taken as held by the tyres' steer stiffness, f = sqrt(c / J_sw) / 2 pi with
    c = k_rack r_p^2. The wheel's J_sw / r_p^2 (~600 kg at the rack) is not small against the rack side,
    so the coupled mode of the released wheel on the car lies near, not at, this value."""
    c = steering.compliance_rate_rack_N_per_m * steering.pinion_radius_m ** 2
    return float(np.sqrt(c / steering.steering_wheel_inertia_kgm2) / (2 * np.pi))


def _relative_rotation(mbs, chassis, body, local):
    # the data node counts revolutions, so the angle runs on past +-pi (a steering wheel turns 1.5 times)
    revolutions = mbs.AddNode(NodeGenericData(numberOfDataCoordinates=1, initialCoordinates=[0.0]))
    return mbs.AddMarker(MarkerBodiesRelativeRotationCoordinate(
        bodyNumbers=[chassis, body], nodeNumber=revolutions, localPosition0=local, localPosition1=[0.0, 0.0, 0.0],
        axis0=[float(a) for a in COLUMN_AXIS], visualization={"show": False}))


def build_rack(builder, chassis, steering, link_mass_kg, link_inertia_kgm2) -> Rack:
    mbs = builder.mbs
    c = np.array(steering.rack_centre_m, float)
    local = builder.local(chassis, c)
    rack = builder.body("rack", steering.rack_mass_kg, steering.rack_inertia_kgm2, c)
    builder.prismatic(chassis, rack, c, RACK_AXIS)
    J = steering.steering_wheel_inertia_kgm2
    wheel = builder.body("steering_wheel", link_mass_kg, (J, 0.5 * J, 0.5 * J), c)    # a disc about x
    builder.revolute(chassis, wheel, c, COLUMN_AXIS)
    Ip = PINION_INERTIA_KGM2
    pinion = builder.body("pinion", link_mass_kg, (Ip, 0.5 * Ip, 0.5 * Ip), c)
    builder.revolute(chassis, pinion, c, COLUMN_AXIS)
    markers = {"steering_wheel": _relative_rotation(mbs, chassis, wheel, local),
               "pinion": _relative_rotation(mbs, chassis, pinion, local),
               "rack": mbs.AddMarker(MarkerBodiesRelativeTranslationCoordinate(
                   bodyNumbers=[chassis, rack], localPosition0=local, localPosition1=[0.0, 0.0, 0.0],
                   axis0=[float(a) for a in RACK_AXIS], visualization={"show": False}))}
    rp = steering.pinion_radius_m
    gear = mbs.AddObject(ObjectConnectorCoordinate(markerNumbers=[markers["rack"], markers["pinion"]], factor1=rp))
    coupling = mbs.AddObject(ObjectConnectorCoordinateSpringDamper(
        markerNumbers=[markers["pinion"], markers["steering_wheel"]],
        stiffness=steering.compliance_rate_rack_N_per_m * rp ** 2,
        damping=steering.compliance_damping_rack_Ns_per_m * rp ** 2))
    fixed = mbs.AddNode(NodePointGround())
    zero = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=fixed, coordinate=0))
    hold = mbs.AddObject(ObjectConnectorCoordinate(markerNumbers=[zero, markers["steering_wheel"]], offset=0.0))
    return Rack(mbs=mbs, rack=rack, steering_wheel=wheel, pinion=pinion, hold=hold, gear=gear, coupling=coupling,
                centre=c, pinion_radius_m=rp, markers=markers)
