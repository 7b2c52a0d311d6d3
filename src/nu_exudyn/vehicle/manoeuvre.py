"""Drive a :class:`~nu_exudyn.driver.manoeuvres.Manoeuvre` with the rolling car: the rig of issue 7.

How the manoeuvre's channels become the car's inputs (the rules of :mod:`nu_exudyn.driver.manoeuvres`):

* steering: ``open_loop`` plays the ``steering_wheel`` signal; ``path`` steers with a
  :class:`~nu_exudyn.driver.controllers.PathFollower` on the manoeuvre's path, laid through the car's
  start pose; ``path_then_hold`` follows it until ``conditions.event_s`` and then holds the wheel where
  the driver had it;
* drive: the car's cruise PID on the start speed until ``event_s`` (throughout if there is none), the
  ``drive_torque`` signal after it (or throughout, with ``cruise_control = false``);
* brake: the ``brake_torque`` signal (total, all wheels) as a share of the car's maximum brake torque
  (Table A.2); shares above 1 are refused, not clipped, so that a mis-scaled input is not hidden.

The path's reference point is the rear-axle centre (pure pursuit); the car's pose is its chassis CoG.
"""
import math
from dataclasses import replace

from ..driver.controllers import PathFollower, PurePursuit, with_setpoint
from ..driver.paths import Circle, Polyline
from ..errors import InputError
from ..models.bicycle import bicycle_from_vehicle


class _SwitchedDrive:
    """Cruise control until ``event_s``, then the open-loop torque signal (controller protocol
    ``step(dt, v) -> torque``; the time is counted here, one call per step). ``speed_profile(t)``: the
    cruise control's set speed [m/s] over time (None: the constant set speed)."""

    def __init__(self, cruise, signal, event_s, speed_profile=None):
        self.cruise, self.signal, self.event_s = cruise, signal, event_s
        self.speed_profile = speed_profile
        self.t = 0.0

    def step(self, dt, v_mps):
        self.t += dt
        if self.cruise is not None and (self.event_s is None or self.t < self.event_s):
            if self.speed_profile is not None:
                self.cruise.setpoint_mps = float(self.speed_profile(self.t))
            return self.cruise.step(dt, v_mps)
        return float(self.signal(self.t))


def start_pose(car):
    """(x, y, yaw) of the chassis CoG and the CoG-to-rear-axle distance of the standing car."""
    mc = car.vehicle.mass_case(car.case)
    x = float(mc.body_cog_m[0])
    return x, float(mc.body_cog_m[1]), 0.0, x + car.vehicle.global_.wheelbase_m


def path_through_start(path, car, run_in_m=None):
    """The manoeuvre's path moved so that the car's rear axle starts on it: a circle through the
    origin heading +x is shifted to the rear axle; a polyline starting at x = -run_in (ISO 3888 track,
    entry gate at x = 0) is shifted so that the rear axle starts ``run_in_m`` before the entry gate."""
    x0, y0, _, b = start_pose(car)
    xr = x0 - b
    if isinstance(path, Circle):
        return replace(path, xc_m=path.xc_m + xr, yc_m=path.yc_m + y0)
    if isinstance(path, Polyline):
        shift = xr + (run_in_m if run_in_m is not None else -path.x_m[0])
        return Polyline(tuple(x + shift for x in path.x_m), tuple(y + y0 for y in path.y_m))
    raise InputError("manoeuvre", "path", f"cannot place a {type(path).__name__} path")


def path_follower(car, man) -> PathFollower:
    """Pure pursuit with the bicycle reference's understeer as feed-forward and the manoeuvre's
    integral gain on the path offset (conditions ``preview_time_s``, ``preview_min_m``,
    ``path_offset_integral_gain_rad_per_m_s``)."""
    g = car.vehicle.global_
    ref = bicycle_from_vehicle(car.case, car.vehicle)
    return PathFollower(PurePursuit(
        wheelbase_m=g.wheelbase_m, steering_ratio=g.steer_ratio, rear_axle_offset_m=start_pose(car)[3],
        lookahead_min_m=man.condition("preview_min_m", 5.0), lookahead_time_s=man.condition("preview_time_s", 0.8),
        understeer_gradient_rad_per_mps2=ref.understeer_gradient_rad_per_mps2,
        offset_integral_gain_rad_per_m_s=man.condition("path_offset_integral_gain_rad_per_m_s", 0.0)))


def drive(car, man, speed_mps=None, t_end_s=None, step_s=2e-3, record_every=5, path=None,
          event_s=None, chassis_load=None, follower=None, max_steer_rate_radps=5.0, steer_lag_s=0.0,
          anti_lock=None, speed_profile=None, stop=None):
    """Run ``man`` on ``car`` (a :class:`~nu_exudyn.vehicle.rolling_car.RollingCar`) and return the
    Result. ``speed_mps``, ``t_end_s``, ``event_s`` override the manoeuvre's; ``path`` a placed path
    (default: the manoeuvre's, through the start pose); ``chassis_load(t, state)`` a side load;
    ``follower`` a :class:`PathFollower` (default: :func:`path_follower`). The path follower's
    steering-wheel rate is limited to ``max_steer_rate_radps`` (ASSUMED 5 rad/s = 290 deg/s, a quick
    driver): from the straight start its first command on a circle is a step of up to ~70 deg, which
    the implicit solver does not survive in one step. ``steer_lag_s``: a first-order lag on the
    follower's command (a driver's neuromuscular lag; 0: none). ``anti_lock``: an ABS
    (:class:`~nu_exudyn.vehicle.anti_lock.SlipControl`) on the brakes. ``speed_profile(t)``: the cruise
    control's set speed [m/s] over time; the car starts at ``speed_profile(0)`` (not with ``speed_mps``).
    ``stop(t, state) -> bool``: end the run early once the outcome is decided (see ``RollingCar.run``)."""
    if speed_profile is not None and speed_mps is not None:
        raise ValueError("drive: give speed_mps or speed_profile, not both")
    V = float(speed_profile(0.0) if speed_profile is not None
              else speed_mps if speed_mps is not None else man.speed_mps)
    t_end = float(t_end_s if t_end_s is not None else man.duration_s)
    event = event_s if event_s is not None else man.condition("event_s", None)
    g = car.vehicle.global_
    inputs = man.inputs
    cruise = with_setpoint(car.default_cruise(V), V) if man.cruise_control else None
    drive_ctl = _SwitchedDrive(cruise, inputs.drive_torque_Nm, event, speed_profile)

    def brake(t):
        share = float(inputs.brake_torque_Nm(t)) / g.max_brake_torque_Nm
        if share > 1.0 + 1e-9:
            raise InputError(man.file or man.name, "brake_torque", f"{share * g.max_brake_torque_Nm:.0f} N m "
                             f"exceeds the car's maximum brake torque {g.max_brake_torque_Nm:.0f} N m")
        return share

    if man.steering_mode == "open_loop":
        steer = inputs.steering_wheel_rad
    else:
        placed = path if path is not None else path_through_start(man.path, car)
        follower = follower if follower is not None else path_follower(car, man)
        h = float(step_s)
        held = [None]
        last = [0.0]
        dmax = float(max_steer_rate_radps) * h

        def steer(t, st):
            if man.steering_mode == "path_then_hold" and event is not None and t >= event:
                if held[0] is None:
                    held[0] = last[0]
                return held[0]
            cmd = follower.step(h, placed, st["x"], st["y"], st["yaw"], st["v"], st["vy"], st["yaw_rate"])
            step = cmd - last[0]
            if steer_lag_s > 0.0:
                step *= 1.0 - math.exp(-h / steer_lag_s)
            last[0] += min(max(step, -dmax), dmax)
            return last[0]
    res = car.run(V * 3.6, t_end, step_s=step_s, drive=drive_ctl, brake=brake, steer=steer,
                  chassis_load=chassis_load, record_every=record_every, anti_lock=anti_lock, stop=stop)
    res.meta.update({"manoeuvre": man.name, "manoeuvre_digest": man.digest(), "event_s": event})
    return res


def stiff_steering(car, factor=100.0):
    """Steering without compliance (Fig. 3.5): the coupling of eq. 3.1 made ``factor`` times stiffer."""
    rack = car.fv.axles["front"].rack
    k = car.mbs.GetObjectParameter(rack.coupling, "stiffness")
    car.mbs.SetObjectParameter(rack.coupling, "stiffness", float(k) * factor)
    return car
