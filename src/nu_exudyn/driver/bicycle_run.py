"""Drive a manoeuvre file on the linear bicycle reference: the independent curve beside the full car.

Covers the constant-speed lateral tests (ISO 4138 per speed step, ISO 7401 random and step steer,
ISO 3888-1 lane change, ISO 12021-1 crosswind, Fig. 3.5, and the cornering phase of ISO 7975 /
ISO 9816); the bicycle has no longitudinal dynamics, so braking and power-off are out of its reach. The
manoeuvre semantics are the ones a full-car rig should follow (see :mod:`nu_exudyn.driver.manoeuvres`).
"""
import math

from ..errors import InputError
from ..models.bicycle import BicycleModel
from .controllers import PathFollower, PurePursuit
from .crosswind import CrosswindZone, side_force_N

#: driver defaults where a manoeuvre file does not set them
DEFAULT_PREVIEW_TIME_S = 0.8
DEFAULT_PREVIEW_MIN_M = 5.0


def path_follower_for(manoeuvre, wheelbase_m, steering_ratio, rear_axle_offset_m,
                      understeer_gradient_rad_per_mps2=0.0) -> PathFollower:
    """The path follower a manoeuvre file asks for (``preview_time_s``, ``preview_min_m``,
    ``path_offset_integral_gain_rad_per_m_s`` in its conditions), for a car with these dimensions."""
    c = manoeuvre.condition
    return PathFollower(PurePursuit(
        wheelbase_m, steering_ratio, rear_axle_offset_m=rear_axle_offset_m,
        lookahead_min_m=c("preview_min_m", DEFAULT_PREVIEW_MIN_M),
        lookahead_time_s=c("preview_time_s", DEFAULT_PREVIEW_TIME_S),
        understeer_gradient_rad_per_mps2=understeer_gradient_rad_per_mps2,
        offset_integral_gain_rad_per_m_s=c("path_offset_integral_gain_rad_per_m_s", 0.0)))


def crosswind_zone_for(manoeuvre, car_length_m, cog_behind_front_axle_m) -> CrosswindZone:
    """The wind zone of an ISO 12021-1 file for a car whose CoG is ``cog_behind_front_axle_m`` behind
    the front axle (``wind_zone_start_m`` is measured to the CoG's starting position x = 0)."""
    c = manoeuvre.condition
    force = side_force_N(c("wind_speed_mps"), c("side_area_m2"), c("side_force_coefficient_ratio"))
    return CrosswindZone(zone_start_m=c("wind_zone_start_m"), zone_length_m=c("wind_zone_length_m"),
                         side_force_N=force, car_length_m=car_length_m,
                         front_overhang_m=cog_behind_front_axle_m + c("car_front_ahead_of_front_axle_m"))


def run_on_bicycle(manoeuvre, model: BicycleModel, speed_mps=None, dt_s=0.005, car_length_m=4.775,
                   understeer_feedforward=True) -> dict:
    """Time histories of ``manoeuvre`` on ``model`` at ``speed_mps`` (default: the file's speed).

    Starts in straight running at the start of the path (or the origin heading +x). Path modes use
    :func:`path_follower_for` with the model's own understeer gradient as feed-forward (unless
    ``understeer_feedforward`` is False); ``path_then_hold`` holds the last steering-wheel angle from
    ``conditions.event_s``. A file with ``wind_speed_mps`` adds the front-to-rear crosswind load
    (``car_length_m``: Table A.1). Returns :meth:`BicycleModel.simulate_closed_loop`'s arrays.
    """
    V = speed_mps if speed_mps is not None else manoeuvre.speed_mps
    if V is None:
        raise InputError(manoeuvre.file or manoeuvre.name, "speed_mps",
                         "stepped-speed manoeuvre: pass one of manoeuvre.speeds_mps()")
    mode = manoeuvre.steering_mode
    x0 = y0 = yaw0 = 0.0
    if mode == "open_loop":
        sw = manoeuvre.inputs.steering_wheel_rad

        def steer(t, pose):
            return sw(t)
    else:
        path = manoeuvre.path
        x0, y0 = path.point(0.0)
        yaw0 = path.heading(0.0)
        eta = model.understeer_gradient_rad_per_mps2 if understeer_feedforward else 0.0
        follower = path_follower_for(manoeuvre, model.wheelbase_m, model.steering_ratio, model.b_m, eta)
        hold_from = manoeuvre.condition("event_s") if mode == "path_then_hold" else math.inf
        held = [None]

        def steer(t, pose):
            if t >= hold_from and held[0] is not None:
                return held[0]
            held[0] = follower.step(dt_s, path, pose["x_m"], pose["y_m"], pose["yaw_rad"], V,
                                    pose["vy_mps"], pose["yaw_rate_radps"])
            return held[0]
    load = None
    if manoeuvre.condition("wind_speed_mps", None) is not None:
        zone = crosswind_zone_for(manoeuvre, car_length_m, model.a_m)

        def load(t, x):
            return zone.load(x - x0)
    return model.simulate_closed_loop(V, manoeuvre.duration_s, steer, dt_s=dt_s, lateral_load=load,
                                      x0_m=x0, y0_m=y0, yaw0_rad=yaw0)
