"""The full car on rolling tyres: straight running at a speed with cruise control, drive and brakes.

:class:`RollingCar` settles the car (twin on point springs with the rolling tyre's vertical law), then
builds the car with :class:`~.rolling.CarTyre` on every wheel, the rear-axle drive torque of a PI
cruise control on the forward speed (reaction on the chassis: a body-mounted final drive), brake torques
between wheels and hubs with the front/rear split of Table A.2, and integrates with generalized-alpha.
:meth:`RollingCar.run` returns a :class:`~nu_exudyn.results.Result` of time histories in SI units:
chassis CoG position/velocity/acceleration and attitude, the rack's lateral acceleration relative to
the chassis at the rack centre, the steering wheel's rotational acceleration, the compliance torque and
the rack force (:meth:`~.steering.Rack.outputs`; the wheel is held unless the caller released the rack), the front-left hub force (from the equations of motion of the bodies
below the hub, the wheel and its tyre body's: tyre force + unbalance + weight - m a), and each tyre's
forces, slips and camber. Any tyre body (:mod:`~nu_exudyn.models.tyre_body`) goes on any corner (``tyre_models``).
"""
from dataclasses import dataclass
import math
import time as _time

import exudyn as exu
import numpy as np

from ..errors import InputError
from ..models.magic_formula import MagicFormulaTyre
from ..models.nonuniformity import Nonuniformity
from ..models.tyre_body import tyre_body
from ..params.tyre import load_tyre
from ..params.vehicle import load_vehicle
from ..results import Result
from .assembly import FullVehicle, CORNERS, G
from ..driver.controllers import CruisePID
from .rolling import CarTyre, BRAKE_SPIN_SCALE_RADPS, brake_torque
from .corner_tyres import CornerTyre, corner_tyre, corner_tyre_params

_POS, _VEL, _ACC = exu.OutputVariableType.Position, exu.OutputVariableType.Velocity, exu.OutputVariableType.Acceleration
_ROT, _OMEGA = exu.OutputVariableType.RotationMatrix, exu.OutputVariableType.AngularVelocity
_COORD = exu.OutputVariableType.Coordinates


class RunFailed(RuntimeError):
    """The time integration of :meth:`RollingCar.run` gave up at ``time_s``; ``partial`` is the Result
    recorded up to there (None if nothing was recorded), so a caller can say what the car was doing
    when it failed (a handling limit reached, or a numerical failure of a car still in control)."""

    def __init__(self, message, time_s, partial=None):
        super().__init__(message)
        self.time_s = float(time_s)
        self.partial = partial


def _check_corners(field, mapping):
    unknown = set(mapping) - set(CORNERS)
    if unknown:
        raise InputError(field, ", ".join(sorted(unknown)), f"unknown corner; known: {', '.join(CORNERS)}")
    if not mapping and field == "corner_tyres":
        raise InputError(field, "corners", "name at least one corner")


@dataclass(frozen=True)
class CarState:
    """Everything a run of :class:`RollingCar` continues from: Exudyn's system state ([ODE2, ODE2_t, ODE1,
    AE, data], ``GetSystemState``), the staggered tyre states (per corner [u or kappa', alpha']) and the
    cruise controller's :class:`~nu_exudyn.driver.controllers.PIDState` (None: no drive)."""

    system: tuple
    tyres: dict
    drive: object = None


_STANDING = {}


def _standing_car(vehicle, case, tyre, params, preload, corner_params):
    """(the car standing on point-spring tyres at its static equilibrium, its settled corner loads and
    ride heights) for the vehicle, load case, tyre set, strut preloads and corner free radii, built once
    per process: it does not depend on the non-uniformity or the tyre bodies, so every point of a study
    shares it (its static solve was ~0.4 s of each chapter-5 point). Read only after it is settled."""
    # the parameter sets themselves (frozen, hashable): a set changed with dataclasses.replace keeps its
    # content_hash, but not its equality
    key = (vehicle, case, params,
           None if preload is None else tuple(sorted(preload.items())),
           tuple(corner_params[n].rf0_m for n in CORNERS))
    if key not in _STANDING:
        standing = FullVehicle(vehicle, case=case, tyre=tyre, preload=preload, tyre_free_radius_m=params.rf0_m)
        for n, spring in standing.tyres.items():
            # the standing car on each tyre's own free radius, so that it settles where the rolling one would
            dr = corner_params[n].rf0_m - params.rf0_m
            if dr:
                offset = list(standing.mbs.GetObjectParameter(spring, "offset"))
                standing.mbs.SetObjectParameter(spring, "offset", [offset[0], offset[1], offset[2] + dr])
        if len(_STANDING) >= 8:
            _STANDING.pop(next(iter(_STANDING)))
        _STANDING[key] = (standing, standing.static_equilibrium())
    return _STANDING[key]


class RollingCar:
    """The BMW e39 on four rolling tyres.

    ``nonuniformity``: carried by ``nonuniform_corner`` (default front left), whose longitudinal force is
    the contact law's (``nonuniform_longitudinal``); the other wheels use ``longitudinal``.
    ``corner_tyres``: instead, a non-uniform tyre on any corner, corner -> :class:`~.corner_tyres.CornerTyre`
    (its non-uniformity, free-radius offset and mounting angle) or a bare Nonuniformity; every corner
    named carries ``nonuniform_longitudinal``, the others are uniform. The hub force is recorded at
    ``nonuniform_corner`` if it is named, else at the first corner named (in ``CORNERS`` order).
    ``brake(t)`` -> share of the maximum brake torque [0..1]; ``drive``: a controller with
    ``step(dt, v_mps) -> torque_Nm`` (default: :meth:`default_cruise` at the start speed);
    ``drive=False``: no drive torque.
    ``tyre_models``: corner -> tyre body name (models.tyre_body.TYRE_MODELS); others single point.
    """

    def __init__(self, vehicle=None, case="unloaded", tyre="radial_vehicle", nonuniformity=None,
                 nonuniform_corner="fl", longitudinal="magic_formula", nonuniform_longitudinal="contact_law",
                 mf_file=None, preload=None, tyre_models=None, corner_tyres=None):
        self.vehicle = car = vehicle if vehicle is not None else load_vehicle()
        self.case = case
        self.tyre = load_tyre(tyre)
        if nonuniform_corner not in CORNERS:
            raise ValueError(f"nonuniform_corner {nonuniform_corner!r}: expected one of {CORNERS}")
        if corner_tyres is None:
            corner_tyres = {nonuniform_corner: CornerTyre(nonuniformity or Nonuniformity())}
        elif nonuniformity is not None:
            raise InputError("RollingCar", "nonuniformity", "give either nonuniformity or corner_tyres, not both")
        else:
            corner_tyres = {n: corner_tyre(v) for n, v in dict(corner_tyres).items()}
            _check_corners("corner_tyres", corner_tyres)
            if nonuniform_corner not in corner_tyres:
                nonuniform_corner = next(n for n in CORNERS if n in corner_tyres)
        self.corner_tyres = corner_tyres
        self.nonuniform_corner = nonuniform_corner
        self.nonuniformity = corner_tyres[nonuniform_corner].mounted_nonuniformity
        tyre_models = dict(tyre_models or {})
        _check_corners("tyre_models", tyre_models)
        #: the tyre set of each corner (a free-radius offset changes rf0 and re)
        self.corner_params = {n: corner_tyre_params(self.tyre, corner_tyres[n].free_radius_offset_m)
                              if n in corner_tyres else self.tyre for n in CORNERS}
        bodies = {n: tyre_body(tyre_models.get(n, "single_point"), self.corner_params[n],
                               corner_tyres[n].mounted_nonuniformity if n in corner_tyres else None)
                  for n in CORNERS}
        standing, settled = _standing_car(car, case, tyre, self.tyre, preload, self.corner_params)
        self.settled = dict(settled)
        self._standing = standing
        self.fv = FullVehicle(car, case=case, tyre=tyre, preload=standing.preload_N, point_tyres=False)
        mbs, b = self.fv.mbs, self.fv.builder
        self.mbs, self.builder = mbs, b
        # the spin is the tyre's own coordinate (see .rolling): the wheel body stays locked to the hub and
        # keeps only its tilt inertia about the axle
        spin_inertia = car.wheel.rim_Iyy_kgm2
        for c in self.fv.corners.values():
            inertia = list(mbs.GetObjectParameter(c.wheel, "inertia"))
            inertia[1] = inertia[0] * 1e-3
            mbs.SetObjectParameter(c.wheel, "inertia", inertia)
        self.tyres = {}
        for name, c in self.fv.corners.items():
            body = bodies[name]
            if body.mass_kg:
                # the body takes its mass from the wheel (the wheel data hold rim + tyre)
                mbs.SetObjectParameter(c.wheel, "mass", car.wheel.mass_kg - body.mass_kg)
                b.total_mass_kg -= body.mass_kg       # the body's own adds it back
            side = "left" if name[1] == "l" else "right"
            mf = MagicFormulaTyre.from_file(mf_file, side=side)
            t = CarTyre(name, body, mf, nonuniform_longitudinal if name in corner_tyres else longitudinal)
            t.attach(b, c.wheel, (c.contact_point[0], c.contact_point[1], 0.0), spin_inertia, car.wheel.mass_kg)
            self.tyres[name] = t
        self.drive = None
        self.brake = None
        self.anti_lock = None
        self._add_drive_and_brakes()

    # ---- drive and brakes ----
    def _add_drive_and_brakes(self):
        self._drive_torque = 0.0
        self._chassis_torque = self.mbs.CreateTorque(itemNumber=self.fv.chassis, show=False)

    def _wheel_torques(self, t, h=0.0):
        """(spin torque, hub reaction about the axle) [N m] per corner: brake against the wheel's spin
        relative to its hub (scaled by the anti-lock's factor, advanced over ``h``, when there is one),
        drive shared by the rear wheels (reacted by the body-mounted final drive)."""
        g = self.vehicle.global_
        out = {}
        demand = min(max(float(self.brake(t)), 0.0), 1.0) if self.brake is not None else 0.0
        for name, tyre in self.tyres.items():
            Tb = 0.0
            Td = 0.5 * self._drive_torque if name[0] == "r" else 0.0
            tyre.braked = False
            if self.brake is not None:
                share = g.brake_front_share if name[0] == "f" else 1.0 - g.brake_front_share
                level = demand
                o = tyre.last
                # the spin coordinate is the wheel's spin relative to its hub (the hub's own rotation is
                # added in the contact kinematics): the brake acts on it
                rel = tyre.rim_spin_rate(self.mbs)
                if self.anti_lock is not None and o:
                    level *= self.anti_lock.update(name, h, o["kappa_kinematic"], o["V_mps"])
                cap = 0.5 * share * g.max_brake_torque_Nm * level
                tyre.braked = cap > 0.0
                if o and tyre.contact is tyre.rim and h > 0.0:
                    # stick: the torque that stops the relative spin in the step, against the tyre's
                    # moment about the axle and the drive (both of the last step: staggered)
                    hold = -tyre.Iyy * rel / h - o["M_axle_Nm"] - Td
                    Tb = brake_torque(cap, rel, hold)
                else:
                    # a separate tyre body's sidewalls act on the rim within the step: smooth brake
                    Tb = -cap * math.tanh(rel / BRAKE_SPIN_SCALE_RADPS)
            out[name] = (Tb + Td, -Tb)
        return out

    # ---- initial state ----
    def _set_initial_state(self, speed_mps):
        """Standing car's settled coordinates; every body moving at ``speed_mps`` along x, wheels
        rolling at V/re."""
        src, dst = self._standing.mbs, self.mbs
        for node in range(src.systemData.NumberOfNodes()):   # the spin nodes come after these
            fields = dst.GetNode(node)
            if not fields["nodeType"].startswith("RigidBody"):
                continue            # data nodes (switches) start as they are; ground has no state
            q = np.atleast_1d(np.asarray(src.GetNodeOutput(node, _COORD), float))
            dst.SetNodeParameter(node, "initialCoordinates", list(map(float, q)))
            v = np.zeros(len(q))
            v[0] = speed_mps
            dst.SetNodeParameter(node, "initialVelocities", list(map(float, v)))
        for name, t in self.tyres.items():
            t.state = [0.0, 0.0]
            c = self.fv.corners[name]
            Fz = self.settled[f"{name}_load_N"]
            z = t.contact_height(self.settled[f"{name}_wheel_centre_dz_m"] + c.wheel_centre[2], Fz)
            wheel_q = np.atleast_1d(np.asarray(src.GetNodeOutput(t.rim.node, _COORD), float))
            t.set_initial_state(dst, wheel_q, Fz, speed_mps, speed_mps / self._effective_radius(t.law, z))
        dst.Assemble()
        for t in self.tyres.values():
            t.advance(dst, 0.0)        # loads of the initial state

    @staticmethod
    def _effective_radius(law, r):
        """re of the law at axle height r: Vsx = V - Omega re, read from du/dt at u = 0."""
        vsx0 = -law(0.0, 0.0, 1.0, r, 0.0)[2]
        vsx1 = -law(0.0, 1.0, 1.0, r, 0.0)[2]
        return vsx0 - vsx1

    # ---- continuing a run ----
    def get_state(self) -> CarState:
        """The state the last run ended in (see :class:`CarState`)."""
        sysd = self.mbs.systemData
        return CarState(system=tuple(np.array(v, float) for v in sysd.GetSystemState()),
                        tyres={n: tuple(float(x) for x in t.state) for n, t in self.tyres.items()},
                        drive=self.drive.state if self.drive is not None else None)

    def _restore_state(self, state: CarState):
        """Start the next run from ``state`` (a car with the same bodies: a uniform twin's state starts a
        non-uniform car). Exudyn starts from the Initial configuration; Current is set too, so that the
        tyres' loads of the start are read from it."""
        self.mbs.Assemble()
        sysd = self.mbs.systemData
        for conf in (exu.ConfigurationType.Initial, exu.ConfigurationType.Current):
            sysd.SetSystemState([list(map(float, v)) for v in state.system], configuration=conf)
        for name, t in self.tyres.items():
            t.state = list(state.tyres[name])
            t.advance(self.mbs, 0.0)        # loads (and camber) of the start state; h = 0 keeps the slip states
        if self.drive is not None and state.drive is not None:
            self.drive.state = state.drive

    # ---- running ----
    def default_cruise(self, speed_mps):
        """PI cruise control on the forward speed, limited to the first-gear torque of Table A.2
        (245 N m x 13.23); bandwidth ~0.3 Hz, far below the body modes it must not disturb."""
        g = self.vehicle.global_
        limit = g.engine_torque_Nm * g.first_gear_ratio
        return CruisePID(kp=1500.0, ki=800.0, setpoint_mps=speed_mps, u_min_Nm=-limit, u_max_Nm=limit)

    def state(self) -> dict:
        """Chassis state for drivers: road x, y [m], yaw [rad], forward/lateral body velocity [m/s],
        yaw rate [rad/s]."""
        mbs, n = self.mbs, self.builder.node(self.fv.chassis)
        p, v = mbs.GetNodeOutput(n, _POS), mbs.GetNodeOutput(n, _VEL)
        R = mbs.GetNodeOutput(n, _ROT)
        w = mbs.GetNodeOutput(n, _OMEGA)
        yaw = math.atan2(R[3], R[0])
        c, s_ = math.cos(yaw), math.sin(yaw)
        return {"x": p[0], "y": p[1], "yaw": yaw, "v": c * v[0] + s_ * v[1], "vy": -s_ * v[0] + c * v[1],
                "yaw_rate": w[2]}

    def run(self, speed_kmh, t_end_s, step_s=1e-3, drive=None, brake=None, steer=None, chassis_load=None,
            record_every=1, spectral_radius=0.8, progress=None, newton_tolerance=1e-8, anti_lock=None,
            initial_state: CarState = None, record=None, stop=None) -> Result:
        """Drive from ``speed_kmh`` (straight ahead, settled) for ``t_end_s``.

        ``drive``: controller with ``step(dt, v_mps) -> torque`` (None: :meth:`default_cruise` at the
        start speed; False: no drive torque). ``brake(t)``: share of the maximum brake torque.
        ``steer(t, state) -> delta_sw`` [rad] (state: :meth:`state`), or an open-loop signal
        ``steer(t)`` (anything with ``sample``); None: steering wheel held straight.
        ``chassis_load(t, state) -> (Fy_N, Mz_Nm)``: a side force and yaw moment on the chassis CoG
        (crosswind), world y and z. ``anti_lock``: a :class:`~nu_exudyn.vehicle.anti_lock.SlipControl`
        that scales each wheel's brake torque (None: no ABS). ``initial_state``: a :class:`CarState`
        (:meth:`get_state`) to continue from instead of the settled standstill car set to the speed.
        ``record``: the Result channels to record (names as in the Result, e.g. ``hub_Fz_N``, ``fl_phi_rad``;
        ``time`` and ``drive_torque_Nm`` always), None: all; each group of channels costs Exudyn output
        calls every step, so a rig that reads a few records those (a tyre's channels refresh its
        ``last`` Fz and phi only when recorded).
        ``stop(t, state) -> bool``: end the run at the first step where it says True (a manoeuvre whose
        outcome is decided, e.g. a car that spun); the Result's ``meta["stopped_s"]`` is then that time
        (else None) and its histories end there.
        """
        V = float(speed_kmh) / 3.6
        if not (math.isfinite(V) and V >= 0.0):
            raise ValueError(f"speed_kmh must be a finite number >= 0, got {speed_kmh!r}")
        self.drive = self.default_cruise(V) if drive is None else (drive or None)
        self.brake = brake
        self.anti_lock = anti_lock
        if anti_lock is not None:
            anti_lock.reset()
        if initial_state is None:
            self._set_initial_state(V)
        mbs, fv = self.mbs, self.fv
        chassis_node = self.builder.node(fv.chassis)
        rack = fv.axles["front"].rack
        rack_node = self.builder.node(rack.rack)
        rack_local = self.builder.local(fv.chassis, rack.centre)
        fl = self.tyres[self.nonuniform_corner]
        steer_fn = None
        if steer is not None:
            steer_fn = (lambda t, st, sig=steer: sig(t)) if hasattr(steer, "sample") else steer
        self._steer_cmd = 0.0
        if steer_fn is not None:
            rack.steer(lambda t: self._steer_cmd)
        side = self.mbs.CreateForce(itemNumber=fv.chassis, localPosition=[0.0, 0.0, 0.0], show=False) \
            if chassis_load is not None else None
        yaw_moment = self.mbs.CreateTorque(itemNumber=fv.chassis, show=False) if chassis_load is not None else None
        if side is not None:
            mbs.Assemble()
        keys = ("time", "x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az", "roll", "pitch", "yaw", "yaw_rate",
                "v_body", "vy_body", "ay_body", "ax_body", "v_wheels", "beta", "delta_sw", "fl_steer", "fr_steer", "rl_steer", "rr_steer",
                "rack_ay_rel", "hub_Fx", "hub_Fy", "hub_Fz", "drive_torque",
                "steering_wheel_acc", "steering_torque", "rack_force")
        rec = {k: [] for k in keys}
        for name in self.tyres:
            for q in ("Fx", "Fy", "Fz", "Omega", "kappa", "alpha", "gamma", "phi"):
                rec[f"{name}_{q}"] = []
        h = float(step_s)
        counter = [0]
        stopped = [None]

        def pre_step(mbs_, t):
            st = self.state() if (steer_fn is not None or chassis_load is not None or stop is not None) else None
            if stop is not None and stop(t, st):
                stopped[0] = float(t)
                return False            # Exudyn ends the integration here, successfully
            if self.drive is not None:
                v = float(np.asarray(mbs_.GetNodeOutput(chassis_node, _VEL))[0]) if st is None else st["v"]
                self._drive_torque = self.drive.step(h, v)
            else:
                self._drive_torque = 0.0
            if steer_fn is not None:
                self._steer_cmd = float(steer_fn(t + h, st))
            if chassis_load is not None:
                fy, mz = chassis_load(t + h, st)
                mbs_.SetLoadParameter(side, "loadVector", [0.0, float(fy), 0.0])
                mbs_.SetLoadParameter(yaw_moment, "loadVector", [0.0, 0.0, float(mz)])
            torques = self._wheel_torques(t, h)
            for name, tyre in self.tyres.items():
                tyre.advance(mbs_, h, *torques[name])
            a = self.tyres["rl"].last["spin_axis"]
            mbs_.SetLoadParameter(self._chassis_torque, "loadVector", [-self._drive_torque * x for x in a])
            return True

        # what the record reads, by group (``record``: only the groups of the channels asked for; each
        # group costs a few Exudyn output calls a step)
        wanted = (lambda *names: True) if record is None else \
            (lambda *names, _r=frozenset(record): any(self._result_name(n) in _r for n in names))
        want_chassis = wanted(*self._CHASSIS)
        want_wheels, want_delta = wanted("v_wheels"), wanted("delta_sw")
        want_steer = wanted(*(f"{c}_steer" for c in CORNERS))
        want_rack, want_steering = wanted("rack_ay_rel"), wanted(*self._STEERING)
        want_hub = wanted("hub_Fx", "hub_Fy", "hub_Fz")
        tyre_rows = [(name, tyre) for name, tyre in self.tyres.items()
                     if wanted(*(f"{name}_{q}" for q in self._TYRE)) or (want_hub and tyre is fl)]

        def post_step(mbs_, t):
            for tyre in self.tyres.values():
                tyre.end_step(mbs_)
            counter[0] += 1
            if counter[0] % record_every:
                return True
            rec["time"].append(t)
            if want_chassis or want_wheels or want_steer:
                R = np.asarray(mbs_.GetNodeOutput(chassis_node, _ROT)).reshape(3, 3)
                yaw = math.atan2(R[1, 0], R[0, 0])
                c, s_ = math.cos(yaw), math.sin(yaw)
            if want_chassis:
                p = mbs_.GetNodeOutput(chassis_node, _POS)
                v = mbs_.GetNodeOutput(chassis_node, _VEL)
                a = mbs_.GetNodeOutput(chassis_node, _ACC)
                w = mbs_.GetNodeOutput(chassis_node, _OMEGA)
                for i, ax in enumerate("xyz"):
                    rec[ax].append(p[i])
                    rec["v" + ax].append(v[i])
                    rec["a" + ax].append(a[i])
                vb, vyb = c * v[0] + s_ * v[1], -s_ * v[0] + c * v[1]
                rec["roll"].append(math.atan2(R[2, 1], R[2, 2]))
                rec["pitch"].append(-math.asin(max(-1.0, min(1.0, R[2, 0]))))
                rec["yaw"].append(yaw)
                rec["yaw_rate"].append(w[2])
                rec["v_body"].append(vb)
                rec["vy_body"].append(vyb)
                rec["ay_body"].append(-s_ * a[0] + c * a[1])
                # ISO 8855 vehicle axes: the CoG acceleration on the body's horizontal x (heading)
                rec["ax_body"].append(c * a[0] + s_ * a[1])
                rec["beta"].append(math.atan2(vyb, vb) if abs(vb) > 0.1 else 0.0)
            if want_wheels:
                # travel speed: the wheel centres' mean forward speed (the body's pitch adds to the CoG's)
                rec["v_wheels"].append(sum(c * vw[0] + s_ * vw[1] for vw in
                                           (mbs_.GetNodeOutput(t_.rim.node, _VEL) for t_ in self.tyres.values())) / 4.0)
            if want_delta:
                rec["delta_sw"].append(rack.steering_wheel_angle_rad() if hasattr(rack, "steering_wheel_angle_rad") else 0.0)
            if want_steer:
                for corner in ("fl", "fr", "rl", "rr"):
                    Rw = mbs_.GetNodeOutput(self.tyres[corner].rim.node, _ROT)
                    rec[f"{corner}_steer"].append(math.atan2(Rw[3], Rw[0]) - yaw)
            if want_rack:
                a_rack_body = mbs_.GetObjectOutputBody(fv.chassis, _ACC, localPosition=rack_local)
                a_rack = mbs_.GetNodeOutput(rack_node, _ACC)
                rec["rack_ay_rel"].append(a_rack[1] - a_rack_body[1])
            if want_steering:
                # issue 17: the steering wheel's shake, the driver's torque and the tie rods' force on the rack
                for k, x in zip(self._STEERING, rack.outputs(self.builder, fv.chassis)):
                    rec[k].append(x)
            for name, tyre in tyre_rows:
                o = tyre.last      # the horizontal forces of the step just taken
                o["Fz_N"] = tyre.vertical(mbs_)
                o["phi_rad"] = tyre.spin_angle(mbs_)
                for q, k in (("Fx", "Fx_N"), ("Fy", "Fy_N"), ("Fz", "Fz_N"), ("Omega", "Omega_radps"),
                             ("kappa", "kappa_lag"), ("alpha", "alpha_lag_rad"), ("gamma", "gamma_rad"),
                             ("phi", "phi_rad")):
                    rec[f"{name}_{q}"].append(o[k])
                if want_hub and tyre is fl:
                    # the hub holds the corner's bodies below it (wheel, and the tyre body's) against the
                    # tyre's forces, their weight and their inertia
                    # (plain floats: numpy's small arrays cost more than the sums)
                    fx, fy, fz = o["force"]
                    fz += o["Fz_N"]
                    for node, m in tyre.masses:
                        a = mbs_.GetNodeOutput(node, _ACC).tolist()
                        fx -= m * a[0]
                        fy -= m * a[1]
                        fz -= m * (a[2] + G)
                    rec["hub_Fx"].append(fx)
                    rec["hub_Fy"].append(fy)
                    rec["hub_Fz"].append(fz)
            rec["drive_torque"].append(self._drive_torque)
            if progress is not None:
                progress(t)
            return True

        if initial_state is not None:       # after any Assemble above (it resets the initial state)
            self._restore_state(initial_state)
        mbs.SetPreStepUserFunction(pre_step)
        mbs.SetPostStepUserFunction(post_step)
        ss = exu.SimulationSettings()
        ti = ss.timeIntegration
        ti.endTime = float(t_end_s)
        ti.numberOfSteps = int(round(t_end_s / h))
        ti.verboseMode = 0
        ti.generalizedAlpha.spectralRadius = spectral_radius
        ti.newton.useModifiedNewton = True
        ti.newton.relativeTolerance = newton_tolerance
        ss.solution.file.write = False
        ss.linearSolver.solverType = exu.LinearSolverType.EigenSparse
        wall = _time.perf_counter()
        try:
            ok = mbs.SolveDynamic(ss)
            why = "" if ok else "the solver returned failure"
        except exu.SolverError as exc:
            ok, why = False, str(exc)
        finally:
            for tyre in self.tyres.values():
                tyre.state_changed()        # what the last post-step kept is not the next caller's state
        wall = _time.perf_counter() - wall
        if not ok:
            t_fail = float(mbs.sys["dynamicSolver"].it.currentTime) if "dynamicSolver" in mbs.sys else math.nan
            partial = self._result(rec, wall, t_end_s, h, speed_kmh) if rec["time"] else None
            raise RunFailed(f"rolling car: time integration failed at t = {t_fail:.3f} s of {t_end_s:g} s "
                            f"(start {speed_kmh:g} km/h): {why}", t_fail, partial)
        res = self._result(rec, wall, t_end_s, h, speed_kmh)
        res.meta["stopped_s"] = stopped[0]
        return res

    _NAMES = {"x": "x_m", "y": "y_m", "z": "z_m", "vx": "vx_mps", "vy": "vy_mps", "vz": "vz_mps",
              "ax": "ax_mps2", "ay": "ay_mps2", "az": "az_mps2", "roll": "roll_rad", "pitch": "pitch_rad",
              "yaw": "yaw_rad", "yaw_rate": "yaw_rate_radps", "v_body": "v_body_mps", "vy_body": "vy_body_mps",
              "ay_body": "ay_body_mps2", "ax_body": "ax_body_mps2", "v_wheels": "v_wheels_mps", "beta": "beta_rad", "delta_sw": "delta_sw_rad",
              "fl_steer": "fl_steer_rad", "fr_steer": "fr_steer_rad",
              "rl_steer": "rl_steer_rad", "rr_steer": "rr_steer_rad", "rack_ay_rel": "rack_ay_rel_mps2",
              "hub_Fx": "hub_Fx_N", "hub_Fy": "hub_Fy_N", "hub_Fz": "hub_Fz_N", "drive_torque": "drive_torque_Nm",
              "steering_wheel_acc": "steering_wheel_acc_radps2", "steering_torque": "steering_torque_Nm",
              "rack_force": "rack_force_N"}

    #: record keys of the chassis group, of the steering outputs and of each tyre (``{corner}_{q}``)
    _CHASSIS = ("x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az", "roll", "pitch", "yaw", "yaw_rate", "v_body",
                "vy_body", "ay_body", "ax_body", "beta")
    _STEERING = ("steering_wheel_acc", "steering_torque", "rack_force")
    _TYRE = ("Fx", "Fy", "Fz", "Omega", "kappa", "alpha", "gamma", "phi")

    @classmethod
    def _result_name(cls, k) -> str:
        """The Result channel of record key ``k``."""
        if k in cls._NAMES:
            return cls._NAMES[k]
        if k.endswith(("_Fx", "_Fy", "_Fz")):
            return k + "_N"
        if k.endswith("_Omega"):
            return k + "_radps"
        if k.endswith(("_alpha", "_gamma", "_phi")):
            return k + "_rad"
        return k

    def _result(self, rec, wall, t_end_s, h, speed_kmh) -> Result:
        out, units = {}, {}
        for k, v in rec.items():
            if not len(v):
                continue
            key = self._result_name(k)
            out[key] = np.asarray(v, float)
            units[key] = "s" if k == "time" else "-" if k.endswith("_kappa") else key.rsplit("_", 1)[-1]
        return Result(channels=out, units=units,
                      meta={"rig": "full_vehicle_rolling", "case": self.case, "speed_kmh": float(speed_kmh),
                            "step_s": h, "wall_s": wall, "sim_per_wall": float(t_end_s) / wall,
                            "nonuniform_corner": self.nonuniform_corner,
                            "vehicle_hash": self.vehicle.content_hash, "exudyn": exu.__version__})
