"""Closed-loop driver: a cruise-control PID on forward speed and a pure-pursuit path follower.

Both keep their state explicit: :class:`CruisePID` holds a small :class:`PIDState` that ``step`` updates
(``reset`` restores it; ``state`` can be copied to checkpoint), :class:`PurePursuit` is a pure function
of the vehicle pose and returns the arc-length hint to pass back next time.
"""
import math
from dataclasses import dataclass, field, replace

from ..errors import InputError
from ..params._toml import take_number


def _finite(owner, name, value, positive=False, non_negative=False):
    take_number(owner, name, value, positive=positive, non_negative=non_negative)


@dataclass(frozen=True)
class PIDState:
    integral: float = 0.0          # integral of the error [m] (speed error x time)
    last_measurement: float | None = None
    derivative: float = 0.0        # filtered d(-v_meas)/dt [m/s^2]


@dataclass
class CruisePID:
    """Discrete PID holding forward speed: ``step(dt, v_meas) -> drive torque`` [N m].

    u = kp e + ki * integral(e) + kd * d(-v)/dt (+ ``feedforward_Nm``), e = setpoint - v, clipped to
    [``u_min_Nm``, ``u_max_Nm``] (a negative lower limit lets the controller brake or use engine drag).
    The derivative acts on the measurement (no kick when the set speed changes) through a first-order
    filter of time constant ``derivative_filter_s``. Anti-windup by clamping: the integral does not
    grow while the output is saturated in the direction the error pushes it.
    ``initial_output_Nm`` preloads the integral so that a car that starts at the set speed starts with
    that torque (bumpless start).
    """

    kp: float
    ki: float = 0.0
    kd: float = 0.0
    setpoint_mps: float = 0.0
    u_min_Nm: float = -math.inf
    u_max_Nm: float = math.inf
    feedforward_Nm: float = 0.0
    derivative_filter_s: float = 0.05
    initial_output_Nm: float = 0.0
    state: PIDState = field(default_factory=PIDState)

    def __post_init__(self):
        own = "CruisePID"
        for name in ("kp", "ki", "kd"):
            _finite(own, name, getattr(self, name), non_negative=True)
        for name in ("setpoint_mps", "feedforward_Nm", "initial_output_Nm"):
            _finite(own, name, getattr(self, name))
        _finite(own, "derivative_filter_s", self.derivative_filter_s, non_negative=True)
        for name in ("u_min_Nm", "u_max_Nm"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or math.isnan(v):
                raise InputError(own, name, f"must be a number, got {v!r}")
        if not self.u_min_Nm < self.u_max_Nm:
            raise InputError(own, "u_max_Nm", f"must exceed u_min_Nm ({self.u_min_Nm!r}), got {self.u_max_Nm!r}")
        self.reset()

    def reset(self):
        """Back to the start: integral preloaded with ``initial_output_Nm``, no derivative history."""
        pre = 0.0
        if self.ki > 0.0:
            pre = (min(max(self.initial_output_Nm, self.u_min_Nm), self.u_max_Nm) - self.feedforward_Nm) / self.ki
        self.state = PIDState(integral=pre)

    def step(self, dt: float, v_meas: float) -> float:
        if not dt > 0.0:
            raise InputError("CruisePID.step", "dt", f"must be > 0, got {dt!r}")
        st = self.state
        e = self.setpoint_mps - v_meas
        if st.last_measurement is None:
            d = 0.0
        else:
            raw = -(v_meas - st.last_measurement) / dt
            a = dt / (self.derivative_filter_s + dt)
            d = st.derivative + a * (raw - st.derivative)
        integral = st.integral + e * dt
        u_free = self.feedforward_Nm + self.kp * e + self.ki * integral + self.kd * d
        if (u_free > self.u_max_Nm and e > 0.0) or (u_free < self.u_min_Nm and e < 0.0):
            integral = st.integral
            u_free = self.feedforward_Nm + self.kp * e + self.ki * integral + self.kd * d
        self.state = PIDState(integral=integral, last_measurement=float(v_meas), derivative=d)
        return float(min(max(u_free, self.u_min_Nm), self.u_max_Nm))


@dataclass(frozen=True)
class SteerCommand:
    steering_wheel_rad: float
    s_m: float               # arc length of the nearest path point: pass back as ``s_hint``
    lateral_offset_m: float  # signed distance of the rear axle from the path, + = left of it
    curvature_per_m: float   # the pursuit arc's curvature


@dataclass(frozen=True)
class PurePursuit:
    """Pure-pursuit steering on a path (:class:`~nu_exudyn.driver.paths.Circle` or ``Polyline``).

    From the rear-axle centre (``rear_axle_offset_m`` behind the reference point the caller gives, e.g.
    b for the CoG), the goal is the path point ``L_d = max(lookahead_min_m, lookahead_time_s * v)`` of
    arc length ahead of the nearest point; the arc through the rear axle tangent to the heading and
    through the goal has curvature k = 2 y_goal / d^2 (goal in vehicle axes, d its distance). Road-wheel
    angle delta = atan(L k) + ``understeer_gradient_rad_per_mps2`` * v^2 k (the kinematic angle plus the
    steady-state understeer correction; 0 for a kinematic car), steering-wheel angle = ratio * delta,
    limited to +-``max_steering_wheel_rad``. On a circle a kinematic car then follows the circle
    exactly (its radius is the only self-consistent one).
    """

    wheelbase_m: float
    steering_ratio: float
    rear_axle_offset_m: float = 0.0
    lookahead_min_m: float = 5.0
    lookahead_time_s: float = 0.8
    understeer_gradient_rad_per_mps2: float = 0.0
    max_steering_wheel_rad: float = 4.0 * math.pi
    offset_integral_gain_rad_per_m_s: float = 0.0

    def __post_init__(self):
        own = "PurePursuit"
        _finite(own, "wheelbase_m", self.wheelbase_m, positive=True)
        _finite(own, "steering_ratio", self.steering_ratio, positive=True)
        _finite(own, "rear_axle_offset_m", self.rear_axle_offset_m)
        _finite(own, "lookahead_min_m", self.lookahead_min_m, positive=True)
        _finite(own, "lookahead_time_s", self.lookahead_time_s, non_negative=True)
        _finite(own, "understeer_gradient_rad_per_mps2", self.understeer_gradient_rad_per_mps2)
        _finite(own, "max_steering_wheel_rad", self.max_steering_wheel_rad, positive=True)
        _finite(own, "offset_integral_gain_rad_per_m_s", self.offset_integral_gain_rad_per_m_s, non_negative=True)

    def lookahead_m(self, v: float) -> float:
        return max(self.lookahead_min_m, self.lookahead_time_s * abs(v))

    def __call__(self, path, x: float, y: float, yaw: float, v: float, s_hint=None,
                 lateral_velocity_mps=None, yaw_rate_radps=None, offset_integral_m_s=0.0) -> SteerCommand:
        """Steering for the pose (x, y, yaw) and forward speed v of the reference point. With its lateral
        velocity and the yaw rate (vehicle axes) the arc is laid along the rear axle's velocity instead
        of the heading, which removes the offset the rear slip angle causes on a car with tyre slip.
        ``offset_integral_m_s`` (the time integral of ``lateral_offset_m``, kept by the caller or by
        :class:`PathFollower`) adds ``-offset_integral_gain_rad_per_m_s`` times it to the road-wheel angle:
        integral action that removes what the understeer feed-forward leaves of the offset."""
        c, s = math.cos(yaw), math.sin(yaw)
        xr, yr = x - self.rear_axle_offset_m * c, y - self.rear_axle_offset_m * s
        course = yaw
        if lateral_velocity_mps is not None and yaw_rate_radps is not None and v > 0.0:
            course += math.atan2(lateral_velocity_mps - self.rear_axle_offset_m * yaw_rate_radps, v)
        c, s = math.cos(course), math.sin(course)
        s_near, offset = path.nearest(xr, yr, s_hint)
        gx, gy = path.point(s_near + self.lookahead_m(v))
        dx, dy = gx - xr, gy - yr
        y_loc = -s * dx + c * dy
        d2 = dx * dx + dy * dy
        k = 2.0 * y_loc / d2 if d2 > 0.0 else 0.0
        delta = (math.atan(self.wheelbase_m * k) + self.understeer_gradient_rad_per_mps2 * v * v * k
                 - self.offset_integral_gain_rad_per_m_s * offset_integral_m_s)
        sw = min(max(self.steering_ratio * delta, -self.max_steering_wheel_rad), self.max_steering_wheel_rad)
        return SteerCommand(sw, s_near, offset, k)


@dataclass
class PathFollower:
    """A :class:`PurePursuit` with its state: the arc-length hint and the offset integral.

    ``step(dt, path, x, y, yaw, v, vy=None, yaw_rate=None) -> steering-wheel angle [rad]``; the
    integral is advanced with the offset of the previous command (explicit, like a sampled driver)."""

    pursuit: PurePursuit
    s_hint: float | None = None
    offset_integral_m_s: float = 0.0
    last: SteerCommand | None = None

    def step(self, dt, path, x, y, yaw, v, vy=None, yaw_rate=None) -> float:
        if self.last is not None:
            self.offset_integral_m_s += self.last.lateral_offset_m * dt
        cmd = self.pursuit(path, x, y, yaw, v, self.s_hint, vy, yaw_rate, self.offset_integral_m_s)
        self.s_hint, self.last = cmd.s_m, cmd
        return cmd.steering_wheel_rad


def with_setpoint(pid: CruisePID, setpoint_mps: float) -> CruisePID:
    """A copy of ``pid`` (fresh state) holding another speed."""
    return replace(pid, setpoint_mps=setpoint_mps, state=PIDState())
