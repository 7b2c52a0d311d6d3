"""Issue 17 on the car: the lateral non-uniformities on the rolling car's tyre and the steering outputs.

Default run: the mounting of the lateral terms on each side (no time integration). Slow: the conicity
pull against a bicycle model written here, and its mirror image on the other front corner."""
from dataclasses import replace

import numpy as np
import pytest

from nu_exudyn.models.effects.conicity import Conicity
from nu_exudyn.models.effects.ply_steer import PlySteer
from nu_exudyn.models.magic_formula import MagicFormulaTyre
from nu_exudyn.models.nonuniformity import Nonuniformity
from nu_exudyn.models.tyre_body import tyre_body
from nu_exudyn.params.tyre import load_tyre
from nu_exudyn.params.vehicle import load_vehicle
from nu_exudyn.vehicle.rolling import CarTyre

TYRE = "radial_vehicle"


def _tyre(corner, *effects):
    body = tyre_body("single_point", load_tyre(TYRE), Nonuniformity(tuple(effects)))
    return CarTyre(corner, body, MagicFormulaTyre.from_file(None), "contact_law")


def _car_axes(t, phi=0.3):
    fy_t, mz = t.lateral(phi)
    return t.side * fy_t, mz


def test_conicity_mirrors_between_front_corners_and_ply_steer_does_not():
    """A tyre fitted with its reference side out: a conicity F pulls the left tyre to +y (its reference
    side) and the same tyre on the right to -y, its aligning moment (-s t F at trail t) mirrored too; a
    ply-steer pulls the same way on both sides (it reverses with the axes and with the direction)."""
    F, t = 120.0, 0.01
    fy_l, mz_l = _car_axes(_tyre("fl", Conicity(F, t)))
    fy_r, mz_r = _car_axes(_tyre("fr", Conicity(F, t)))
    assert (fy_l, mz_l) == pytest.approx((F, -t * F))
    assert (fy_r, mz_r) == pytest.approx((-F, t * F))
    p_l = _car_axes(_tyre("fl", PlySteer(F, t)))
    p_r = _car_axes(_tyre("fr", PlySteer(F, t)))
    assert p_l == pytest.approx((F, -t * F)) and p_r == pytest.approx(p_l)
    # the mirror-image tyre (ply-steer of opposite sign) on the right gives the mirrored answer
    assert _car_axes(_tyre("fr", PlySteer(-F, t))) == pytest.approx((-F, t * F))


def test_in_plane_non_uniformity_adds_no_lateral_term():
    from nu_exudyn.models.effects.runout import RadialRunout
    t = _tyre("fl", RadialRunout.first_harmonic(1e-3))
    assert t.lateral.is_zero and not t._lateral


def _centred_car():
    car = load_vehicle()
    m = car.unloaded
    return replace(car, unloaded=replace(m, body_cog_m=(m.body_cog_m[0], 0.0, m.body_cog_m[2])))


def _pull(corner, F, speed_kmh=60.0, t_end=3.0):
    """The symmetric car with a conicity on one front tyre, the driver holding the heading (PD on yaw):
    the steady road-wheel angle (mean of the front wheels' steer) that cancels the pull."""
    from nu_exudyn.rigs.full_vehicle import _preload
    from nu_exudyn.vehicle.rolling_car import RollingCar
    car = RollingCar(vehicle=_centred_car(), nonuniformity=Nonuniformity((Conicity(F),)), nonuniform_corner=corner,
                     preload=_preload("unloaded"))
    yaw0 = []

    def steer(t, st):
        if not yaw0:
            yaw0.append(st["yaw"])
        return -10.0 * (st["yaw"] - yaw0[0]) - 2.0 * st["yaw_rate"]

    res = car.run(speed_kmh, t_end, steer=steer, record_every=10)
    late = res["time"] > t_end - 0.5
    wheel = 0.5 * (res["fl_steer_rad"] + res["fr_steer_rad"])
    Ky = sum(abs(car.tyres[c].mf.cornering_stiffness(float(np.mean(res[f"{c}_Fz_N"][late])))) for c in ("fl", "fr"))
    return res, late, float(np.mean(wheel[late])), Ky


@pytest.mark.slow
def test_conicity_pull_is_the_bicycle_models_and_the_mirror_car_mirrors_it():
    """Bicycle model (linear, steady, straight: r = 0, a_y = 0, so both axle forces vanish): the front
    axle carries C_f (delta - v/V) + F = 0 and the rear -C_r v/V = 0, so v = 0 and the cancelling road-
    wheel angle is delta = -F / C_f, C_f the two front tyres' cornering stiffness at their loads. The
    symmetric car's own offsets cancel in the half-difference of the car and its mirror image (the same
    conicity on the front right), which must be the mirror answer: steer, hub Fy and rack force."""
    F = 300.0
    left, late, d_l, Ky = _pull("fl", F)
    right, _, d_r, _ = _pull("fr", F)
    delta = 0.5 * (d_l - d_r)
    assert delta == pytest.approx(-F / Ky, rel=0.10)
    assert abs(np.mean(left["yaw_rate_radps"][late])) < 1e-3
    for k in ("hub_Fy_N", "rack_force_N", "delta_sw_rad"):
        a, b = float(np.mean(left[k][late])), float(np.mean(right[k][late]))
        assert a == pytest.approx(-b, rel=0.02, abs=1e-6), k


def _order1(res, corner, key, t_from):
    """Order-1 phasor (x = Im(X e^{i phi})) of channel ``key`` in the tyre's own angle, by least squares
    with a mean and a linear trend over t >= t_from."""
    t = res["time"]
    m = t >= t_from
    phi = res[f"{corner}_phi_rad"][m]
    A = np.column_stack([np.sin(phi), np.cos(phi), np.ones(m.sum()), t[m] - t[m].mean()])
    c = np.linalg.lstsq(A, res[key][m], rcond=None)[0]
    return complex(c[0], c[1])       # a sin + b cos = Im((a + i b) e^{i phi})


def _straight(corner, effects, speed_kmh=80.0, t_end=2.0):
    from nu_exudyn.rigs.full_vehicle import _preload
    from nu_exudyn.vehicle.rolling_car import RollingCar
    car = RollingCar(vehicle=_centred_car(), nonuniformity=Nonuniformity(tuple(effects)), nonuniform_corner=corner,
                     preload=_preload("unloaded"))
    return car.run(speed_kmh, t_end)


@pytest.mark.slow
def test_no_lateral_nonuniformity_no_hub_lfv_and_the_mirror_tyre_mirrors_it():
    """The symmetric car at 80 km/h: with no non-uniformity the hub's order-1 Fy is below 1 % of the one
    an LFV of 60 N peak-to-peak brings; the mirror-image tyre on the front right (its LFV phase -p - pi:
    mounted reference side out it sees the material angle -phi, :func:`~nu_exudyn.vehicle.rolling.mounting`)
    gives the mirrored hub Fy, -1 times the front left's, within 3 %."""
    from nu_exudyn.models.effects.lateral_force_variation import LateralForceVariation
    p = 0.4
    t0 = 1.0
    lfv_l = _order1(_straight("fl", (LateralForceVariation.of_pp({1: 60.0}, {1: p}),)), "fl", "hub_Fy_N", t0)
    none = _order1(_straight("fl", ()), "fl", "hub_Fy_N", t0)
    lfv_r = _order1(_straight("fr", (LateralForceVariation.of_pp({1: 60.0}, {1: -p - np.pi}),)), "fr", "hub_Fy_N", t0)
    assert abs(lfv_l) > 20.0
    assert abs(none) < 0.01 * abs(lfv_l)
    assert abs(lfv_r + lfv_l) < 0.03 * abs(lfv_l)


def test_the_mirror_tyre_on_the_front_right_mirrors_the_car_at_every_instant():
    """Reduced form of the two slow tests above: the symmetric car with a conicity and an LFV on the front
    left, and with the mirror-image tyre (same conicity, LFV phase -p - pi) on the front right, over the
    first 0.25 s: hub Fy, rack force and lateral acceleration are mirrored sample by sample (the car's
    mirror symmetry holds in the transient too)."""
    from nu_exudyn.models.effects.lateral_force_variation import LateralForceVariation
    p = 0.4
    left = _straight("fl", (Conicity(150.0), LateralForceVariation.of_pp({1: 60.0}, {1: p})), t_end=0.25)
    right = _straight("fr", (Conicity(150.0), LateralForceVariation.of_pp({1: 60.0}, {1: -p - np.pi})), t_end=0.25)
    assert np.ptp(left["hub_Fy_N"]) > 30.0
    for k in ("hub_Fy_N", "rack_force_N", "ay_mps2"):
        scale = float(np.max(np.abs(left[k])))
        assert float(np.max(np.abs(left[k] + right[k]))) < 1e-3 * scale, k
