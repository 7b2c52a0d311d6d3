"""The full car driving straight at constant speed with a non-uniform tyre (chapter 5, full-vehicle rows).

:func:`straight_run` runs :class:`~nu_exudyn.vehicle.rolling_car.RollingCar` with the non-uniform tyre
on the front-left wheel (uniform tyres elsewhere, cruise control holding the speed, steering wheel held)
through the one periodic steady state of every rig (:mod:`.steady`, via :class:`StraightRunRig`), then
reports the last whole revolutions of the front-left wheel: the force the wheel puts on its hub (x
forward, z up, world axes; the thesis's "force at the wheel-hub revolute joint"), the chassis CoG
accelerations and the steering rack's lateral acceleration relative to the chassis. Amplitudes are half
the peak-to-peak of the wheel-periodic part (as the chapter-5 rows of the other models), with harmonics
1-4 of wheel rotation beside them.

The car's rule (its declared :class:`~.steady.Periodicity`): a window of at least 2 s of whole
revolutions after 4 s of settling (the body bounce, damping ratio ~0.2 at 1.2 Hz, decays to ~1 %),
split into two halves that are synchronously averaged after a quadratic trend in time is removed (the
car's slow speed and attitude drift); tolerance 3 % between the halves. A run that misses it is rerun
longer (the car cannot continue a run) and, if still aperiodic, reported with ``converged = False``.
"""
from functools import lru_cache
import math

import numpy as np

from ..analysis.periodic import periodicity_error
from ..results import Result
from .steady import ORDERS, Periodicity, steady_point

SETTLE_S = 4.0
MIN_WINDOW_S = 2.0
N_REV = 2
PERIODIC_TOL = 0.03         # the car pulls and yaws slowly (lateral CoG offset): 3 % between half-windows
FORCE_FLOOR_N = 1.0
MAX_EXTENSIONS = 1          # a rerun costs the whole run again (twice as long)
#: channel of the RollingCar Result -> column stem and unit of the study
CHANNELS = {"hub_Fx_N": ("Fx", "N"), "hub_Fz_N": ("Fz", "N"), "hub_Fy_N": ("Fy", "N"),
            "ax_mps2": ("ax", "mps2"), "ay_mps2": ("ay", "mps2"), "az_mps2": ("az", "mps2"),
            "rack_ay_rel_mps2": ("rack_ay_rel", "mps2")}


def lane_keeper(car, speed_mps, t_end_s):
    """A driver holding the start line (pure pursuit, 1.5 s preview): the car's own asymmetry (the
    lateral CoG offset its corner weights imply) would otherwise make it drift and yaw slowly, which
    modulates the wheel loads at a frequency that is not a wheel order."""
    from ..driver.controllers import PathFollower, PurePursuit
    from ..driver.paths import Polyline
    g = car.vehicle.global_
    b = g.wheelbase_m + car.vehicle.mass_case(car.case).body_cog_m[0]      # CoG to rear axle (x < 0)
    follower = PathFollower(PurePursuit(wheelbase_m=g.wheelbase_m, steering_ratio=g.steer_ratio,
                                        rear_axle_offset_m=b, lookahead_min_m=5.0, lookahead_time_s=1.5,
                                        offset_integral_gain_rad_per_m_s=0.002))
    h, line = [None], []

    def steer(t, state):
        if not line:        # the line through the start position, along x
            line.append(Polyline((state["x"] - 10.0, state["x"] + speed_mps * t_end_s + 200.0),
                                 (state["y"], state["y"])))
        dt = t - h[0] if h[0] is not None else 1e-3
        h[0] = t
        return follower.step(max(dt, 1e-6), line[0], state["x"], state["y"], state["yaw"], state["v"],
                             state["vy"], state["yaw_rate"])
    return steer


@lru_cache(maxsize=4)
def _preload(case):
    """Strut preloads of the kerb position (K&C rig under the static load): once per process."""
    from ..vehicle.assembly import FullVehicle
    return FullVehicle(case=case).preload_N


class StraightRunRig:
    """The full car's constant-speed operating point in the rig protocol of :mod:`.steady`.

    The states are the recorded channels themselves (the car's outputs are not recomputed from a
    state); a run cannot be continued, so an extension reruns the car longer from its settled start.
    """

    output_units = {stem: unit for stem, unit in CHANNELS.values()}
    state_channels = tuple(CHANNELS) + ("fl_Fz_N",)

    def __init__(self, tyre, nonuniformity, speed_kmh: float, case: str = "unloaded",
                 step_s: float = 1e-3, settle_s: float = SETTLE_S, n_rev: int = N_REV, keep_lane: bool = False,
                 tyre_model: str = "single_point"):
        if not (math.isfinite(speed_kmh) and speed_kmh > 0.0):
            raise ValueError(f"speed_kmh must be > 0 for straight running, got {speed_kmh!r}")
        from ..vehicle.rolling_car import RollingCar
        self.build = lambda: RollingCar(case=case, tyre=tyre, nonuniformity=nonuniformity, preload=_preload(case),
                                        tyre_models={"fl": tyre_model})
        self.car, self._fresh = self.build(), True
        self.law = self.car.tyres[self.car.nonuniform_corner].law
        self.speed_kmh, self.step_s, self.settle_s, self.keep_lane = float(speed_kmh), step_s, settle_s, keep_lane
        self.V = self.speed_kmh / 3.6
        self.periodicity = Periodicity(tolerance=PERIODIC_TOL, force_floor_N=FORCE_FLOOR_N, n_rev=n_rev,
                                       min_window_s=MIN_WINDOW_S, detrend=True, max_extensions=MAX_EXTENSIONS)

    def start(self):
        """No state to start from (the car settles itself); the settling time; the wheel's spin rate."""
        return None, self.settle_s, self.V / self.law.re0_m

    def run(self, t_end: float, x0, period_s: float) -> Result:
        """The car from its settled start over [0, t_end] at the fixed step (``period_s`` is not used:
        the generalized-alpha step is the car's own setting)."""
        if not self._fresh:          # a RollingCar is driven once
            self.car = self.build()
        self._fresh = False
        steer = lane_keeper(self.car, self.V, t_end) if self.keep_lane else None
        res = self.car.run(self.speed_kmh, t_end, step_s=self.step_s, steer=steer)
        phi = res[f"{self.car.nonuniform_corner}_phi_rad"]
        return Result(channels={**res.channels, "phi": phi}, units={**res.units, "phi": "rad"},
                      meta={**res.meta, "steps": int(len(res["time"])), "final_state": None})

    def output_channels(self, states: dict) -> dict:
        return {stem: states[ch] for ch, (stem, _) in CHANNELS.items()}

    def contact_fz(self, states: dict):
        return states["fl_Fz_N"]


def straight_run(tyre, nonuniformity, speed_kmh: float, case: str = "unloaded", step_s: float = 1e-3,
                 settle_s: float = SETTLE_S, n_rev: int = N_REV, keep_lane: bool = False,
                 tyre_model: str = "single_point") -> dict:
    """One operating point: scalars with units in their names (see the module docstring).
    ``tyre_model``: the tyre body (models.tyre_body) of the non-uniform front-left tyre."""
    rig = StraightRunRig(tyre, nonuniformity, speed_kmh, case, step_s, settle_s, n_rev, keep_lane, tyre_model)
    st = steady_point(rig)
    out = st.scalars(ORDERS)
    for stem, unit in CHANNELS.values():
        out[f"{stem}_amp_{unit}"] = out[f"{stem}_pp_{unit}"] / 2
    res = st.result
    # the car's means are time means of the whole window (a better level estimate than the last half
    # for a slowly drifting car), as the settle-and-window run reported them
    start, end = st.window_rad
    window = (res["phi"] >= start) & (res["phi"] <= end)
    for ch, (stem, unit) in CHANNELS.items():
        out[f"{stem}_mean_{unit}"] = float(np.mean(res[ch][window]))
    for stem in ("Fx", "Fz"):
        out[f"{stem}_periodicity_error"] = periodicity_error(st.blocks[stem], FORCE_FLOOR_N)
    out.update({"az_body_amp_mps2": out["az_amp_mps2"], "wheel_frequency_Hz": rig.V / rig.law.re0_m / (2 * math.pi),
                "speed_mean_kmh": float(np.mean(res["vx_mps"][res["time"] > settle_s]) * 3.6),
                "lateral_drift_m": float(res["y_m"][-1] - res["y_m"][0]),
                "simulated_s": st.simulated_s, "steps": st.steps, "sim_per_wall": res.meta["sim_per_wall"]})
    return out


def full_vehicle_resonances(tyre: str, case: str = "unloaded") -> list:
    """The rolling car's named eigenfrequencies as typed records (their wheel-order speeds follow)."""
    from ..analysis.wheel_orders import Resonance
    from ..models.contact import ContactLaw
    from ..params.tyre import load_tyre
    from ..vehicle.assembly import FullVehicle
    from ..vehicle.eigen import modes
    fv = FullVehicle(case=case, tyre=tyre, rolling=True, preload=_preload(case))
    fv.static_equilibrium()
    re = ContactLaw(load_tyre(tyre)).re0_m
    return [Resonance("full_vehicle", "point_spring", name, float(f), re) for name, f in modes(fv).items()]
