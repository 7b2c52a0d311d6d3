"""Rolling tyres on the full vehicle (issue 5 item 3): one contact law, Magic Formula slips, drive/brake.

Each wheel carries one tyre whose forces act on the wheel body (ISO 8855 road frame, flat road z = 0):

* vertical: the package's one contact law (:class:`~nu_exudyn.models.contact.ContactLaw`, eqs.
  4.1-4.12) at the wheel's loaded radius r (wheel centre to road along the wheel plane), as the user
  function of an Exudyn Cartesian spring between a road point under the wheel and the wheel centre, so
  that Exudyn differentiates it into the Newton Jacobian. The non-uniform tyre gets its runout /
  stiffness variation at its spin angle phi relative to the hub; the uniform ones are the same law with
  no non-uniformity.
* longitudinal: ``"contact_law"`` -- the thesis's transient tyre (eqs. 4.5-4.6, state u, Fx = CFx u;
  linear, for straight running: the non-uniform tyre of chapter 5); ``"magic_formula"`` -- PAC2002 at
  the lagged slip kappa' (state), which saturates (braking, traction).
* lateral force and aligning moment: PAC2002
  (:class:`~nu_exudyn.models.magic_formula.MagicFormulaTyre`) at the lagged slip angle alpha' (state)
  and the wheel's camber, combined with kappa' (= u/sigma_kappa for the contact-law tyre). The thesis's
  non-uniform tyre had no lateral force; ours has it, so every wheel holds the car on track.
* lateral non-uniformities (issue 17: conicity, ply-steer, LFV, lateral runout / wobble): the fixed
  axle's lateral contact law (:class:`~nu_exudyn.models.lateral_contact.LateralLaw`, the one copy) at the
  wheel's spin angle, added to the PAC2002 Fy and Mz (superposition: the offsets are small against the
  cornering forces, Pacejka's zero-slip offsets S_Hy/S_Vy act the same way); mounted by
  :func:`mounting`. Choices: the law's terms are the low-speed machine values (lateral runout's already
  carry the relaxation over the travelled distance, which does not depend on speed), independent of
  the load, faded at standstill and zero in lift-off like the other horizontal forces.
* moments about the wheel centre: horizontal forces act at the contact point, shifted along the heading
  by drc/dphi, which gives the thesis's moment -Fz drc/dphi about the axle (eq. 4.11).
* standstill (issue 20): on a braked wheel below VXLOW = 1 m/s the lagged forces fade into dry
  friction on the contact's slip velocity, in the vertical spring's user function (so implicit), and
  the brake holds a wheel it can hold (:func:`brake_torque`): a stop ends at rest instead of rolling
  back on the slip states. Unbraked wheels keep the lagged forces at every speed.

The tyre body (:mod:`~nu_exudyn.models.tyre_body`) decides what the contact acts on: the single-point
tyre's on the wheel itself, the rigid ring's on a ring body that :meth:`TyreBody.attach` puts on the wheel
through the in-plane sidewalls (x, z along the wheel's axes, spin). Drive and brake torques and their
hub reactions always act on the rim (the wheel body and its spin coordinate).

Wheel spin is its own coordinate: the wheel body stays locked to its hub (it carries the wheel's mass
and tilt inertia) and a ``Node1D`` with the spin inertia Iyy carries the rotation angle phi and rate
Omega; the tyre's moment about the axle acts on it, the rest of the moment and the forces on the wheel
body. With the spinning wheel as a rigid body instead, its joint Jacobian turns with the wheel
(0.07 rad a step at 80 km/h) and Newton needed 8 iterations and a Jacobian every 3 steps (3.4 and none
at standstill). The gyroscopic moment of the spinning wheel, -Iyy Omega (omega_hub x a), is applied to
the wheel body each step.

Time stepping (measured, see ``bench/bench_vehicle.py``): the slip states and the horizontal forces
are advanced once per step, before the implicit step, from the converged state of the previous step
(exact exponential update of the linear lag equations over the step), and held during the Newton
iteration. Done implicitly (ODE1 nodes and user-function loads), Exudyn needs 6-8 Newton iterations
and a Jacobian per step because loads are not in its Jacobian: 0.16 simulated s per wall s, against
~1 staggered. The staggering is first order in the step: the order of the error is shown by a test
that halves the step (tests/integration/test_car_step_halving.py).

Fully staggered, Fx lags the spin rate and the wheel-centre speed by a step: a delayed spring on the
spin / slip loop (u ~ re phi - x over a short time), whose negative damping ~ h bounded the step (the
wheel's loop: 0.49 ms at 5 km/h; the rigid ring's ~117 Hz spin / slip mode: 0.16 ms at 5 km/h). So the
longitudinal force's dependence on the END-of-step spin rate Omega and wheel-centre speed V (along the
heading ex) is implicit (:meth:`CarTyre.advance`). The lag's input -Vsx is taken linear over the step
(first-order hold: the exact update x+ = x e^(-lh) + g in_0 + w1 (in_1 - in_0), g = (1 - e^(-lh)) / l,
w1 ~ h/2 the end input's weight, :func:`_end_weight`); with d(-Vsx)/dOmega = re (the contact law's
rolling radius) and d(-Vsx)/dV = -1 the end-of-step force is Fx + c (re dOmega - dV), c = CFx w1
(contact law) or the Magic Formula's slope dFx/dkappa' (one extra evaluation) times w1 / sigma_kappa.
It acts on the contact body along ex and, as the torque -r Fx, on its spin coordinate: a (non-symmetric)
damping matrix about the step start's rates on (body x, y, spin), an Exudyn ``ObjectGenericODE2`` whose
damping matrix and force vector are set every step, so it is in Exudyn's Newton Jacobian analytically,
with no Python in the iteration (``CoordinateSpringDamperExt``'s Jacobian ignores its factors in Exudyn
1.13: 3-10x the Newton iterations). After the step (:meth:`CarTyre.end_step`) the slip state, the
recorded Fx and the body force take the Omega and V reached, so the state is the exact update for that
input. The lateral slip, Fy and Mz stay staggered. Measured on the car (growth of the spin oscillation
from the rolling start, 1.5-3 s): the single-point car at 1 ms decays at 1.2-1.9 1/s at 1, 2 and 5 km/h
(fully staggered it grew at 0.8 1/s at 2 km/h); the ring car at 1-2.5 ms at 1 and 5 km/h at 1.0-2.1 1/s.
With only Omega implicit the ring car diverged at 1 km/h and 1 ms, and the body force lagging the spin
torque moved the 20 km/h hub Fx amplitude by 1.6 % at 1 ms. The end-of-step input instead of the
first-order hold (w1 = g: backward rather than trapezoidal in the input) was as stable but first order:
hub Fx 1.4 % (80 km/h) and 1.2 % (150 km/h) off the step/4 result, against 0.3 % and 0.4 %. The
standstill fade scales c with the lagged forces (gone at rest, where the stick friction takes over); a
lift-off has none.
"""
import math

import exudyn as exu
import numpy as np
from exudyn.itemInterface import (LoadCoordinate, MarkerBodyPosition, MarkerNodeCoordinate, MarkerNodePosition,
                                  Node1D, ObjectConnectorCartesianSpringDamper,
                                  ObjectGenericODE2, ObjectRotationalMass1D,
                                  VObjectConnectorCartesianSpringDamper as VCartesian,
                                  VObjectGenericODE2 as VGeneric,
                                  VObjectRotationalMass1D as VRotor)

from ..models.contact import contact_core, rolling_radius
from ..models.lateral_contact import LateralLaw
from ..models.magic_formula import MagicFormulaTyre
from ..models.tyre_body import TyreBody, WheelCarrier

LONGITUDINAL_MODELS = ("contact_law", "magic_formula")
#: spin-rate scale [rad/s] of the smooth brake (torque = -T tanh(Omega_rel/scale)): the sliding brake
#: near rest when it cannot hold the wheel, and the brake of a tyre body with its own spin (the rigid
#: ring: its sidewalls act on the rim within the step, so no holding torque is known); alone, the wheel
#: crept at ~0.15 m/s under full torque and spun on at 1.5 rad/s after the stop
BRAKE_SPIN_SCALE_RADPS = 0.5
#: below this spin rate of the wheel relative to its hub [rad/s] a brake that can hold the wheel holds it
#: (stick): the holding torque instead of the sliding one (see :func:`brake_torque`)
BRAKE_STICK_SPIN_RADPS = 1.0
#: forward speed [m/s] below which the contact fades from the lagged slips to a stick (PAC2002's VXLOW,
#: 1 m/s in its files): at standstill the relaxation equations have no decay (|V| / sigma = 0), so a
#: lagged slip left over from the stop (the locked wheel's -0.2, beyond the force peak) kept the full
#: braking force on a car at rest; with nothing to balance it the car rolled back at 1 m/s. Below VXLOW
#: the horizontal forces fade, with PAC2002's (1 + cos(pi V / VXLOW)) / 2, into dry friction at the
#: wheel centre (see :meth:`CarTyre.standstill_friction`), which the implicit solver holds: no tread
#: deflection is stored at rest, so none is released into a roll-back
STANDSTILL_SPEED_MPS = 1.0
#: ASSUMED slip speed [m/s] over which the standstill friction rises to mu Fz (regularised Coulomb
#: friction: a car held by it creeps at most this fast under a push of its full friction)
STANDSTILL_CREEP_MPS = 0.01

#: kappa' step [-] of the Magic Formula's slope dFx/dkappa' (one extra evaluation a step; the slip of
#: straight running is ~1e-3, the force peak's ~0.1)
_SLOPE_STEP = 1e-5
#: a slope is reused while kappa' and alpha' stay within this of where it was taken, the camber within
#: ten times it [rad] and Fz within this share: the slope only sets the gain of Fx's implicit share within
#: a step (the force itself is the Magic Formula's at the state), and the extra evaluation every step of
#: the three uniform tyres was 15 % of the car's step in straight running, where it changes by < 1e-3
_SLOPE_REUSE = 1e-4

_POS, _VEL = exu.OutputVariableType.Position, exu.OutputVariableType.Velocity
_ROT, _OMEGA = exu.OutputVariableType.RotationMatrix, exu.OutputVariableType.AngularVelocity
_COORD, _COORD_T = exu.OutputVariableType.Coordinates, exu.OutputVariableType.Coordinates_t


def _cross(a, b):
    """3-vector cross product on plain sequences (np.cross costs ~40 us a call in a user function)."""
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def contact_frame(p, R):
    """Road-plane frame of a wheel: heading ex, lateral ey, spin axis a, downward wheel-plane direction
    d, loaded radius r [m] (centre to road along d) and camber gamma [rad] (MF sign: about +x)."""
    a = (R[1], R[4], R[7])                       # wheel y axis: column 1 of the row-major matrix
    n = math.hypot(a[0], a[1])
    ex = (a[1] / n, -a[0] / n, 0.0)              # a x ez, normalised
    ey = (-ex[1], ex[0], 0.0)                    # ez x ex
    d = _cross(a, ex)
    r = p[2] / -d[2]
    return ex, ey, a, d, r, math.asin(max(-1.0, min(1.0, a[2])))


def _read(mbs, node, kind, memo, key):
    """``mbs.GetNodeOutput`` as a float or a list of floats, through ``memo`` (a dict, or None: read)."""
    if memo is not None:
        x = memo.get(key)
        if x is not None:
            return x
    x = mbs.GetNodeOutput(node, kind)
    if not isinstance(x, float):
        x = x.tolist()
    if memo is not None:
        memo[key] = x
    return x


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def standstill_weight(V_mps) -> float:
    """Share of the stick contact in the horizontal forces at forward speed V: 1 at rest, 0 from
    :data:`STANDSTILL_SPEED_MPS` on, PAC2002's low-speed fade between."""
    v = abs(V_mps)
    if v >= STANDSTILL_SPEED_MPS:
        return 0.0
    return 0.5 * (1.0 + math.cos(math.pi * v / STANDSTILL_SPEED_MPS))


def brake_torque(capacity_Nm, rel_spin_radps, hold_Nm, stick_spin_radps=BRAKE_STICK_SPIN_RADPS):
    """Dry-friction brake [N m] on a wheel spinning at ``rel_spin_radps`` relative to its hub: the
    holding torque ``hold_Nm`` (what stops the relative spin within the step) when the wheel is nearly at
    rest and the brake can give it, else the sliding torque ``-capacity sign(spin)``, smoothed over
    :data:`BRAKE_SPIN_SCALE_RADPS` only where the wheel is near rest but the brake cannot hold it."""
    cap = abs(float(capacity_Nm))
    if cap == 0.0:
        return 0.0
    if abs(rel_spin_radps) < stick_spin_radps and abs(hold_Nm) <= cap:
        return float(hold_Nm)
    return -cap * math.tanh(rel_spin_radps / BRAKE_SPIN_SCALE_RADPS)


def _lag_gain(decay, h):
    """d x(h) / d target_rate of the exact step of dx/dt = target_rate - decay x over h: (1 - e^(-decay h)) / decay."""
    if decay * h < 1e-9:
        return h
    return -math.expm1(-decay * h) / decay


def _end_weight(decay, h):
    """d x(h) / d target_rate(h) of the exact step of dx/dt = target_rate - decay x over h with the input
    linear over the step (first-order hold): the end-of-step input's weight, h/2 - decay h^2/6 + ..."""
    lh = decay * h
    if lh < 1e-3:
        return h * (0.5 - lh / 6.0 + lh * lh / 24.0)
    return _lag_gain(decay, h) - (1.0 - math.exp(-lh) * (1.0 + lh)) / (decay * decay * h)


def _lag_step(x, target_rate, decay, h):
    """Exact step of dx/dt = target_rate - decay x over h with frozen inputs (decay >= 0)."""
    if decay * h < 1e-9:
        return x + target_rate * h
    return x * math.exp(-decay * h) + target_rate * _lag_gain(decay, h)


def mounting(corner: str):
    """(side, rolling direction) of a tyre on a corner ("fl", "rr", ...) for its lateral terms.

    Choice: every tyre is mounted with its reference side (the lateral law's +y_t, models/effects/
    lateral_base) outboard, as a car's tyres are fitted with their serial side out. On a left corner the
    tyre's axes are the car's (y_t = +y, x_t = y_t x z = +x: the car rolls it 'clockwise', s = +1); on a
    right corner y_t = -y and x_t = -x, so forward travel is its counter-clockwise run (s = -1) and its
    Fy is -Fy_t in car axes (Mz about the common z stays). Consequences: a conicity pulls towards the
    tyre's reference side, so the same tyre on the other front corner pulls the other way (the mirror
    image); a ply-steer pulls the same way on either side (it reverses with both the axes and the
    direction), as uniformity practice has it; a mirrored car takes the mirror-image tyre (ply-steer of
    opposite sign). The in-plane law reads the spin angle phi on both sides unchanged: the phase between
    a right tyre's lateral terms (material angle -phi) and its in-plane ones is that of the mirror tyre."""
    side = 1 if corner[1] == "l" else -1
    return side, side


class CarTyre:
    """One tyre on one wheel of the car.

    ``vertical(mbs)`` is the vertical contact law (the spring's user function); ``advance(mbs, h)``
    steps the slip states over h and sets the horizontal force and torque loads for that step.
    """

    def __init__(self, name, body: TyreBody, mf: MagicFormulaTyre, longitudinal):
        if longitudinal not in LONGITUDINAL_MODELS:
            raise ValueError(f"longitudinal tyre model {longitudinal!r}: expected one of {LONGITUDINAL_MODELS}")
        self.name, self.body, self.mf, self.longitudinal = name, body, mf, longitudinal
        self.law = law = body.law
        self.rim = self.contact = None     # WheelCarrier of the rim and of the contact body: see attach()
        self.wheel_node = self.spin_node = None     # the contact body's node and spin coordinate
        self.Iyy = 0.0                     # the contact body's spin inertia
        self.state = [0.0, 0.0]            # [u (contact law) or kappa' (MF), alpha'] at the step start
        self.last = None                   # outputs of the last advance()
        self._sigma = law.constants.sigma
        n = law.nonuniformity
        self._uniform = n.is_uniform
        # the lateral non-uniformities: the fixed axle's lateral contact law (one copy), mounted as
        # :func:`mounting` says, on top of the Magic Formula's Fy and Mz
        self.side, direction = mounting(name)
        self.lateral = LateralLaw(n, direction)
        self._lateral = not self.lateral.is_zero
        self._loads = self._rim_loads = None
        self.masses = ()                   # (node, mass) of every body of the corner below the hub
        self.spring = None
        self._cos_camber = None           # of the step start: see vertical()
        self._mu = None                   # see _friction()
        self._stick_step = None           # standstill friction of this step, see standstill_friction()
        self.braked = False               # a brake acts on the wheel this step (set by the car's brakes)
        #: the longitudinal force's dependence on the end-of-step spin rate implicit (see :meth:`advance`);
        #: False: the purely staggered update (kept to show what it does at a step beyond its limit)
        self.implicit_spin = True
        #: and its dependence on the end-of-step wheel-centre speed, on the body too (False: on the spin only)
        self.implicit_speed = True
        self._implicit_object = self._n_implicit = self._D = self._f = None    # carrying them: see attach()
        self._implicit = None             # what end_step() needs of the step (see advance())
        self._slope = None                # (kappa', alpha', gamma, Fz, dFx/dkappa') last taken: _mf_slope()
        # node outputs read at the converged state of the step just taken, from end_step() to the next
        # advance() (post-step and pre-step read the same state: each step read it twice); None otherwise
        self._converged = None
        self._rim_spin_key = "rim_spin"

    def spin_angle(self, mbs) -> float:
        """Wheel rotation angle phi about its axle [rad] (0 at the start)."""
        return float(_read(mbs, self.spin_node, _COORD, self._converged, "phi"))

    def spin_rate(self, mbs) -> float:
        return float(_read(mbs, self.spin_node, _COORD_T, self._converged, "spin"))

    def rim_spin_rate(self, mbs) -> float:
        """Spin rate of the rim (where drive and brake act) [rad/s]."""
        return float(_read(mbs, self.rim.spin_node, _COORD_T, self._converged, self._rim_spin_key))

    def vertical(self, mbs, height=None) -> float:
        """Fz [N] of the contact law at the wheel's current loaded radius (``height``: wheel-centre
        height above the road, else read from the wheel). Within a step the camber of the step start
        converts height to loaded radius (r = height / cos(camber): 1e-6 relative change a step)."""
        if height is None or self._cos_camber is None:
            memo = self._converged
            p = _read(mbs, self.wheel_node, _POS, memo, "p")
            R = _read(mbs, self.wheel_node, _ROT, memo, "R")
            r = contact_frame(p if height is None else (p[0], p[1], height), R)[4]
        else:
            r = height / self._cos_camber
        return self.law.radial_force(0.0 if self._uniform else self.spin_angle(mbs), r)

    def advance(self, mbs, h, spin_torque_Nm=0.0, hub_torque_Nm=0.0) -> dict:
        """Step the slip states from the current (converged) wheel state over h; set the loads.
        ``spin_torque_Nm``: drive + brake torque on the wheel spin about its axle; ``hub_torque_Nm``:
        the part of its reaction that the hub takes (the brake's), about the axle."""
        # plain floats: numpy scalars would carry through every operation below and the Magic Formula,
        # several times slower, four tyres every step
        # the state read after the last step, if this one continues from it (h = 0: a state set from outside)
        memo = self._converged if h > 0.0 else None
        node = self.wheel_node
        p, v = _read(mbs, node, _POS, memo, "p"), _read(mbs, node, _VEL, memo, "v")
        R, w = _read(mbs, node, _ROT, memo, "R"), _read(mbs, node, _OMEGA, memo, "w")
        self._converged = memo
        ex, ey, a, d, r, gamma = contact_frame(p, R)
        self._cos_camber = -d[2]
        V = _dot(v, ex)
        Omega = self.spin_rate(mbs)
        phi = 0.0 if self._uniform else self.spin_angle(mbs)
        contact_law = self.longitudinal == "contact_law"
        q_x, alpha_lag = self.state
        # at u = 0 the law's du/dt is -Vsx (eq. 4.5); the lag equations are linear in their states
        rc, drc, cfz, dre = self.law.inputs(phi)
        _, Fz, minus_vsx, _ = contact_core(self.law.constants, rc, drc, cfz, dre, Omega, V, r, 0.0)
        arm = (r * d[0], r * d[1], r * d[2])               # wheel centre -> contact point
        wxr = _cross((w[0] + Omega * a[0], w[1] + Omega * a[1], w[2] + Omega * a[2]), arm)
        Vsy = _dot((v[0] + wxr[0], v[1] + wxr[1], v[2] + wxr[2]), ey)
        Fz_s = max(Fz, 1.0)
        sk, sa = self.mf.relaxation_lengths(Fz_s, gamma)
        if contact_law:
            decay, length = abs(V) / self._sigma, 1.0
        else:
            decay, length = abs(V) / sk, sk
        q_x = _lag_step(q_x, minus_vsx / length, decay, h)
        # the state's sensitivity to the end-of-step spin rate (d(-Vsx)/dOmega = re; d(-Vsx)/dV = -1) with the
        # input linear over the step, see end_step()
        re = rolling_radius(self.law.constants, rc, dre, self.law.constants.rf0 + rc - r)
        dq_dOmega = _end_weight(decay, h) * re / length if (self.implicit_spin and h > 0.0) else 0.0
        alpha_lag = _lag_step(alpha_lag, Vsy / sa, abs(V) / sa, h)
        # only a braked wheel stops and sticks: the free-rolling car at 1-3 km/h (chapter 5's lowest
        # speeds) keeps its tyre's own forces
        w_stick = standstill_weight(V) if self.braked else 0.0
        if w_stick > 0.0:
            # the slips left from before the stop relax as at VXLOW (no deflection stored at rest)
            stick_decay = math.exp(-w_stick * STANDSTILL_SPEED_MPS * h / (self._sigma if contact_law else sk))
            q_x *= stick_decay
            dq_dOmega *= stick_decay
            alpha_lag *= math.exp(-w_stick * STANDSTILL_SPEED_MPS * h / sa)
        self.state = [q_x, alpha_lag]
        kappa_lag = q_x / self._sigma if contact_law else q_x
        Fx_mf, Fy, Mz = self.mf.forces(kappa_lag, alpha_lag, gamma, Fz, V)
        Fx = self.law.constants.CFx * q_x if contact_law else Fx_mf
        if dq_dOmega == 0.0 or Fz <= 0.0:
            dFx_dOmega = 0.0
        elif contact_law:
            dFx_dOmega = self.law.constants.CFx * dq_dOmega
        else:
            # the Magic Formula's slope dFx/dkappa' at this slip (saturating, negative beyond the peak)
            dFx_dOmega = self._mf_slope(kappa_lag, alpha_lag, gamma, Fz, V, Fx_mf) * dq_dOmega
        fy_nu = mz_nu = 0.0
        if self._lateral:
            # phi: the spin angle (0 when the in-plane part is uniform, so read it here)
            fy_t, mz_nu = self.lateral(phi if not self._uniform else self.spin_angle(mbs))
            fy_nu = self.side * fy_t
            Fy, Mz = Fy + fy_nu, Mz + mz_nu
        if w_stick > 0.0:
            Fx, Fy, Mz = ((1.0 - w_stick) * f for f in (Fx, Fy, Mz))
            dFx_dOmega *= 1.0 - w_stick
            self._stick_step = (w_stick, ex, ey, r, self._friction(Fz) * max(Fz, 0.0))
        else:
            self._stick_step = None
        if Fz <= 0.0:
            Fx = Fy = Mz = fy_nu = mz_nu = 0.0
        F = [Fx * ex[0] + Fy * ey[0], Fx * ex[1] + Fy * ey[1], 0.0]
        # horizontal forces at the contact point; Fz (applied at the centre by the spring) with its arm
        # shifted by drc/dphi along the heading: the moment -Fz drc/dphi of eq. 4.11
        M = list(_cross(arm, F))
        Mv = _cross((arm[0] + drc * ex[0], arm[1] + drc * ex[1], arm[2]), (0.0, 0.0, Fz))
        M = [M[0] + Mv[0], M[1] + Mv[1], M[2] + Mv[2] + Mz]
        if self.law.nonuniformity.loads_body:
            # the body load (models/effects) on the contact body: force at its centre, moment about
            # the spin axis a (positive as Omega, the sign of -r Fx about a above)
            ub_x, ub_z, ub_m = self.law.nonuniformity.body_load(phi, Omega, r)
            F = [F[i] + ub_x * ex[i] - ub_z * d[i] for i in range(3)]
            M = [M[i] + ub_m * a[i] for i in range(3)]
        M_axle = _dot(M, a)
        gyro = _cross(w, a)             # -Iyy Omega (omega x a): the hub turns the spinning wheel
        if self._rim_loads is None:     # the contact acts on the rim
            M_body = [M[i] + (hub_torque_Nm - M_axle) * a[i] - self.Iyy * Omega * gyro[i] for i in range(3)]
            spin = M_axle + spin_torque_Nm
        else:
            M_body = [M[i] - M_axle * a[i] - self.Iyy * Omega * gyro[i] for i in range(3)]
            spin = M_axle
            I_rim, Om_rim = self.rim.spin_inertia_kgm2, self.rim_spin_rate(mbs)
            mbs.SetLoadParameter(self._rim_loads[0], "loadVector",
                                 [hub_torque_Nm * a[i] - I_rim * Om_rim * gyro[i] for i in range(3)])
            mbs.SetLoadParameter(self._rim_loads[1], "load", spin_torque_Nm)
        # Fx at the end of the step: Fx + c (re dOmega - dV), c = dFx/dOmega / re, on the spin (torque -r Fx
        # about the axle) and on the body (along the heading): dampers about the step start's rates, in
        # Exudyn's Jacobian, so the Newton iteration takes them (see attach(), the module docstring)
        c = dFx_dOmega / re if self.implicit_speed else 0.0
        if self._implicit_object is not None:
            # generalized force -D (qdot - qdot_start) on (contact body x, y, ..., spin): D's rows are the
            # body force along ex, c (re dOmega - dV), and its torque -r about the axle
            # (D as nested lists of floats: numpy's element access and its matrix conversion were ~5 us a
            # tyre a step)
            n, D, f = self._n_implicit, self._D, self._f
            Dn = D[n]
            Dn[n] = r * dFx_dOmega
            for i in (0, 1):
                Di, e = D[i], ex[i]
                Di[n] = -c * re * e
                Dn[i] = -r * c * e
                Di[0], Di[1] = c * e * ex[0], c * e * ex[1]
            for i in (0, 1, n):
                Di = D[i]
                f[i] = Di[0] * v[0] + Di[1] * v[1] + Di[n] * Omega
            mbs.SetObjectParameter(self._implicit_object, "dampingMatrix", D)
            mbs.SetObjectParameter(self._implicit_object, "forceVector", f)
        self._implicit = (dq_dOmega, dFx_dOmega, Omega, c, v, ex, re) if dq_dOmega else None
        if self._loads is not None:
            mbs.SetLoadParameter(self._loads[0], "loadVector", F)
            mbs.SetLoadParameter(self._loads[1], "loadVector", M_body)
            mbs.SetLoadParameter(self._loads[2], "load", spin)
        self._converged = None
        self.last = {"force": F, "torque": M, "Fx_N": Fx, "Fy_N": Fy, "Fx_lag_N": Fx, "Fy_lag_N": Fy, "Fz_N": Fz, "Mz_Nm": Mz, "r_m": r,
                     "Fy_nonuniform_N": fy_nu, "Mz_nonuniform_Nm": mz_nu,
                     "V_mps": V, "Omega_radps": Omega, "phi_rad": phi, "gamma_rad": gamma,
                     "kappa_lag": kappa_lag, "alpha_lag_rad": alpha_lag,
                     "kappa_kinematic": minus_vsx / abs(V) if abs(V) > 0.1 else 0.0, "spin_axis": a, "M_axle_Nm": M_axle,
                     "hub_omega_axle_radps": _dot(w, a)}
        return self.last

    def _mf_slope(self, kappa, alpha, gamma, Fz, V, Fx):
        """dFx/dkappa' of the Magic Formula here [N]: one extra evaluation, reused within :data:`_SLOPE_REUSE`."""
        k = self._slope
        if (k is not None and abs(kappa - k[0]) <= _SLOPE_REUSE and abs(alpha - k[1]) <= _SLOPE_REUSE
                and abs(gamma - k[2]) <= 10.0 * _SLOPE_REUSE and abs(Fz - k[3]) <= _SLOPE_REUSE * abs(k[3])):
            return k[4]
        slope = (self.mf.longitudinal_force(kappa + _SLOPE_STEP, alpha, gamma, Fz) - Fx) / _SLOPE_STEP
        self._slope = (kappa, alpha, gamma, Fz, slope)
        return slope

    def end_step(self, mbs):
        """After the step converged: the slip state, the recorded Fx and the body force with the spin rate
        and wheel-centre speed reached, so that the state is the exact exponential update for the input
        linear over the step (and the forces those the bodies saw). From here to the next :meth:`advance`
        the state is this converged one: what is read of it is kept for that step (:meth:`state_changed`
        when it is changed from outside instead)."""
        self._converged = {}
        if self._implicit is None:
            return
        dq, dF, Omega, c, v, ex, re = self._implicit
        dOmega = self.spin_rate(mbs) - Omega
        o = self.last
        if c:
            v1 = _read(mbs, self.wheel_node, _VEL, self._converged, "v")
            dv = (v1[0] - v[0], v1[1] - v[1])
            dV = ex[0] * dv[0] + ex[1] * dv[1]
            f, dF_body = o["force"], c * (re * dOmega - dV)
            o["force"] = [f[0] + ex[0] * dF_body, f[1] + ex[1] * dF_body, f[2]]
        else:
            dV = 0.0
        self.state[0] += dq * (dOmega - dV / re)
        for k in ("Fx_N", "Fx_lag_N"):
            o[k] += dF * (dOmega - dV / re)
        o["kappa_lag"] = self.state[0] / self._sigma if self.longitudinal == "contact_law" else self.state[0]
        self._implicit = None

    def state_changed(self):
        """The system state is set from outside (after a run): forget what :meth:`end_step` kept."""
        self._converged = None

    def standstill_friction(self, mbs, velocity):
        """World (Fx, Fy) [N] on the contact body's centre at low speed (:data:`STANDSTILL_SPEED_MPS`):
        dry friction mu Fz on the contact's slip velocity (the centre's, less Omega r along the heading),
        regularised over :data:`STANDSTILL_CREEP_MPS` and weighted by the step's share of the stick.
        Evaluated in the spring's user function, so within the Newton iteration (implicit: stable however
        steep); the heading, radius and load are the step start's."""
        if self._stick_step is None:
            return 0.0, 0.0
        w, ex, ey, r, cap = self._stick_step
        vsx = velocity[0] * ex[0] + velocity[1] * ex[1] - self.spin_rate(mbs) * r
        vsy = velocity[0] * ey[0] + velocity[1] * ey[1]
        fx = -w * cap * math.tanh(vsx / STANDSTILL_CREEP_MPS)
        fy = -w * cap * math.tanh(vsy / STANDSTILL_CREEP_MPS)
        if self.last is not None:        # the recorded forces: the lagged share and this
            self.last["Fx_N"] = self.last["Fx_lag_N"] + fx
            self.last["Fy_N"] = self.last["Fy_lag_N"] + fy
        return fx * ex[0] + fy * ey[0], fx * ex[1] + fy * ey[1]

    def _friction(self, Fz_N) -> float:
        """Peak braking friction Fx/Fz of the tyre's Magic Formula, read once at the load of the first
        call (the corner's own load at the stop; it varies by a few % over the loads of a stop)."""
        if self._mu is None:
            Fz = max(float(Fz_N), 100.0)
            self._mu = max(abs(self.mf.forces(-k / 100.0, 0.0, 0.0, Fz)[0]) for k in range(1, 60)) / Fz
        return self._mu

    def attach(self, builder, wheel_body, road_point, spin_inertia_kgm2, wheel_mass_kg):
        """The rim's spin coordinate (``spin_inertia_kgm2`` less the body's), the tyre body on the wheel,
        the vertical spring (road point below the contact body -> its centre) and the loads: force and
        torque on the contact body, torque on its spin coordinate (and on the rim's, if separate)."""
        mbs = builder.mbs
        wheel_node = builder.node(wheel_body)
        rim_spin = self._spin_coordinate(mbs, spin_inertia_kgm2 - self.body.spin_inertia_kgm2)
        self.rim = WheelCarrier(builder=builder, body=wheel_body, node=wheel_node, spin_node=rim_spin,
                                spin_inertia_kgm2=spin_inertia_kgm2 - self.body.spin_inertia_kgm2,
                                masses=((wheel_node, wheel_mass_kg - self.body.mass_kg),))
        self.contact = c = self.body.attach(self.rim)
        if int(c.spin_node) == int(rim_spin):
            self._rim_spin_key = "spin"        # one spin coordinate (the contact acts on the rim)
        self.wheel_node, self.spin_node, self.Iyy = c.node, c.spin_node, float(c.spin_inertia_kgm2)
        self.masses = self.rim.masses + (c.masses if c is not self.rim else ())
        m_road = mbs.AddMarker(MarkerBodyPosition(bodyNumber=builder.ground, localPosition=list(map(float, road_point))))
        m_wheel = mbs.AddMarker(MarkerNodePosition(nodeNumber=c.node))

        def spring(mbs_, t, item, displacement, velocity, stiffness, damping, offset):
            # the road point is at z = 0, so displacement[2] is the contact body's centre height; Exudyn
            # applies -f to marker 1, so f = -Fz ez pushes the wheel up
            # and the standstill friction (none above VXLOW) on the wheel likewise
            if self._stick_step is None:
                return [0.0, 0.0, -self.vertical(mbs_, float(displacement[2]))]
            fx, fy = self.standstill_friction(mbs_, velocity)
            return [-fx, -fy, -self.vertical(mbs_, float(displacement[2]))]

        self.spring = mbs.AddObject(ObjectConnectorCartesianSpringDamper(
            markerNumbers=[m_road, m_wheel], stiffness=[0.0, 0.0, self.law.constants.CFz0],
            springForceUserFunction=spring, visualization=VCartesian(show=False)))
        f = mbs.CreateForce(itemNumber=c.body, localPosition=[0.0, 0.0, 0.0], show=False)
        m = mbs.CreateTorque(itemNumber=c.body, show=False)
        spin = mbs.AddLoad(LoadCoordinate(markerNumber=self._spin_marker(mbs, c.spin_node), load=0.0))
        self._loads = (f, m, spin)
        # the implicit share of Fx (advance()): a damping matrix on the contact body's x, y and spin,
        # updated every step (Exudyn's generic ODE2 object: its matrices are its Jacobian)
        n = len(mbs.GetNode(c.node)["referenceCoordinates"])
        self._n_implicit, self._D, self._f = n, [[0.0] * (n + 1) for _ in range(n + 1)], np.zeros(n + 1)
        zeros = np.zeros((n + 1, n + 1))
        self._implicit_object = mbs.AddObject(ObjectGenericODE2(
            nodeNumbers=[c.node, c.spin_node], massMatrix=zeros, stiffnessMatrix=zeros, dampingMatrix=zeros,
            forceVector=[0.0] * (n + 1), visualization=VGeneric(show=False)))
        if c is not self.rim:
            self._rim_loads = (mbs.CreateTorque(itemNumber=wheel_body, show=False),
                               mbs.AddLoad(LoadCoordinate(markerNumber=self._spin_marker(mbs, rim_spin), load=0.0)))

    def contact_height(self, wheel_centre_height_m, Fz_N) -> float:
        """Static height of the contact body's centre over the road for a wheel-centre height."""
        return wheel_centre_height_m + self.body.static_lift(Fz_N)

    def set_initial_state(self, mbs, wheel_coordinates, Fz_N, speed_mps, Omega):
        """Spin coordinates at Omega, a separate contact body where the body puts it."""
        self._stick_step = self._implicit = self._converged = None
        for node in {self.rim.spin_node, self.spin_node}:
            mbs.SetNodeParameter(node, "initialCoordinates", [0.0])
            mbs.SetNodeParameter(node, "initialVelocities", [float(Omega)])
        if self.contact.initial_state is not None:
            self.contact.initial_state(mbs, wheel_coordinates, Fz_N, speed_mps, Omega)

    @staticmethod
    def _spin_coordinate(mbs, inertia):
        node = mbs.AddNode(Node1D(referenceCoordinates=[0.0], initialCoordinates=[0.0], initialVelocities=[0.0]))
        mbs.AddObject(ObjectRotationalMass1D(nodeNumber=node, inertia=float(inertia), visualization=VRotor(show=False)))
        return node

    @staticmethod
    def _spin_marker(mbs, node):
        return mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=0))
