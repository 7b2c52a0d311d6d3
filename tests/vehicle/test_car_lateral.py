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


def _straight(corner, effects, speed_kmh=80.0, t_end=2.0, mf_file=None, vehicle=None):
    from nu_exudyn.rigs.full_vehicle import _preload
    from nu_exudyn.vehicle.rolling_car import RollingCar
    car = RollingCar(vehicle=vehicle or _centred_car(), nonuniformity=Nonuniformity(tuple(effects)),
                     nonuniform_corner=corner, preload=_preload("unloaded") if vehicle is None else None,
                     mf_file=mf_file)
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


# ---- lateral leakage of an in-plane non-uniformity (issue 17, acceptance point 3) ----
#: PAC2002's side-force shifts at zero slip (S_Hy, S_Vy at nominal load and their load variation)
FY_OFFSETS = ("PHY1", "PHY2", "PVY1", "PVY2")
#: every camber term of the pure side force (camber thrust, its load variation, Ky, muy and Ey with camber)
FY_CAMBER = ("PHY3", "PVY3", "PVY4", "PKY3", "PDY3", "PEY3", "PEY4")


def _tir_without(tmp_path, keys):
    """A test-local copy of the car's Magic Formula file with ``keys`` set to 0 (the shipped data stay)."""
    import re
    from nu_exudyn.models.magic_formula import MagicFormulaTyre
    from nu_exudyn.paths import vehicle_dir
    text = (vehicle_dir() / "tyres" / MagicFormulaTyre.DEFAULT_FILE).read_text()
    for k in keys:
        text, n = re.subn(rf"^({k}\s*=\s*)\S+", r"\g<1>0", text, flags=re.M)
        assert n == 1, k
    path = tmp_path / f"without_{len(keys)}.tir"
    path.write_text(text)
    return path


def _leakage_shares(res, corner="fl", mf_file=None, t0=1.0):
    """The order-1 hub Fy of a run split into named sources, each computed here: the wheel's lateral
    inertia (hub force less tyre force: the corner's bodies below the hub accelerate sideways as the
    suspension moves the wheel laterally with its bounce), and the tyre's side force linearised about
    the run's mean state with partial derivatives of the Magic Formula taken here: slip angle (the lagged
    alpha' of the wheel's scrub velocity and steer), camber (its change with bounce), load at zero slip
    (the PAC2002 offsets S_Hy, S_Vy and the camber thrust varying with Fz) and load at the static slip
    angle (the loaded car's toe: Ky varies with Fz). Returns (shares, hub Fy, hub Fz phasors)."""
    from nu_exudyn.models.magic_formula import MagicFormulaTyre
    mf = MagicFormulaTyre.from_file(mf_file, side="left" if corner[1] == "l" else "right")
    t = res["time"]
    late = t >= t0
    ph = {q: _order1(res, corner, f"{corner}_{q}", t0) for q in ("Fy_N", "Fz_N", "alpha_rad", "gamma_rad", "kappa")}
    base = {arg: float(np.mean(res[f"{corner}_{q}"][late]))
            for arg, q in (("kappa", "kappa"), ("alpha", "alpha_rad"), ("gamma", "gamma_rad"), ("Fz", "Fz_N"))}

    def d(arg, h, **at):
        """Partial derivative of the Magic Formula's Fy in ``arg`` at the mean state (``at``: changed inputs)."""
        x = {**base, **at}
        return (mf.forces(**{**x, arg: x[arg] + h})[1] - mf.forces(**{**x, arg: x[arg] - h})[1]) / (2 * h)
    hub = _order1(res, corner, "hub_Fy_N", t0)
    dFz_zero_slip = d("Fz", 1.0, alpha=0.0)
    shares = {"wheel lateral inertia": hub - ph["Fy_N"],
              "slip angle (scrub, steer)": d("alpha", 1e-5) * ph["alpha_rad"],
              "camber": d("gamma", 1e-5) * ph["gamma_rad"],
              "load at zero slip (offsets, camber thrust)": dFz_zero_slip * ph["Fz_N"],
              "load at the static slip (toe)": (d("Fz", 1.0) - dFz_zero_slip) * ph["Fz_N"],
              "longitudinal slip": d("kappa", 1e-6) * ph["kappa"]}
    return shares, hub, _order1(res, corner, "hub_Fz_N", t0)


def test_in_plane_hub_fy_is_the_wheels_lateral_motion_and_nothing_else():
    """Acceptance point 3 made precise. Radial runout 0.9 mm on the front left of the symmetric car at
    80 km/h: the hub's order-1 Fy is not below 1 % of its Fz (about 13 %), because a McPherson wheel moves
    sideways and steers as it bounces. Split into its named sources (:func:`_leakage_shares`), the wheel's
    lateral inertia and the slip angle its motion gives the tyre carry it (each above 4 % of the hub Fz);
    the static side forces (the PAC2002 offsets, camber thrust, the loaded car's toe) varying with the load
    are below 3 %; what no source explains (the lateral non-uniformity code among it) is below 1 %."""
    from nu_exudyn.models.catalogue import named_nonuniformity
    nu = named_nonuniformity("runout", load_tyre(TYRE), None)
    shares, hub, hub_fz = _leakage_shares(_straight("fl", nu.effects))
    Fz = abs(hub_fz)
    assert abs(hub) > 0.05 * Fz
    assert abs(hub - sum(shares.values())) < 0.01 * Fz
    assert abs(shares["wheel lateral inertia"]) > 0.04 * Fz
    assert abs(shares["slip angle (scrub, steer)"]) > 0.04 * Fz
    static = shares["load at zero slip (offsets, camber thrust)"] + shares["load at the static slip (toe)"]
    assert abs(static) < 0.03 * Fz


def _guided_front(car):
    """The limit of no first-order kinematic coupling at the ride height (a test-local variant of the
    car; the shipped data stay): the strut (and steering) axis vertical through the ball joint, and the
    lower arm's inner joints and the inner tie-rod joint raised by the ride's bump travel (wheel centre
    against the body at the front axle, from the standing car) above the ball joint and the outer
    tie-rod joint, so that at the ride height the arm and the tie rod are level. The wheel then moves
    straight up as it bounces: no camber change, no lateral travel, no bump steer, to first order. What
    it keeps: the compliances (bushings, steering) and the second-order geometry."""
    from nu_exudyn.params.vehicle import Hardpoints
    from nu_exudyn.vehicle.assembly import FullVehicle

    def with_travel(dz):
        hp = car.front.hardpoints
        c = dict(zip(hp.names, hp.coords))
        x, y, z = c["ball_joint"]
        c["strut_top"] = (x, y, c["strut_top"][2])
        for k in ("lca_front", "lca_rear", "tierod_inner"):
            c[k] = (c[k][0], c[k][1], z + dz)
        c["tierod_outer"] = (c["tierod_outer"][0], c["tierod_outer"][1], z)
        return replace(car, front=replace(car.front, hardpoints=Hardpoints(hp.names, tuple(c[n] for n in hp.names))))
    level = with_travel(0.0)
    st = FullVehicle(level, tyre_free_radius_m=load_tyre(TYRE).rf0_m).static_equilibrium()
    return with_travel(st["fl_wheel_centre_dz_m"] - st["front_body_dz_m"])


def _twin_runout_fy(mf_file=None, vehicle=None):
    """The twin of the symmetric car (``vehicle``: a variant of it, with its own kerb preload) at 80 km/h
    with runout 0.9 mm on the front left: (hub Fy, hub Fz, tyre slip-angle share Ky alpha', wheel inertia
    share m_w omega^2 y_w) of order 1, the last two from the twin's state (alpha' of the front left, the
    wheel centre's lateral displacement) and the Magic Formula's Ky here."""
    from nu_exudyn.models.catalogue import named_nonuniformity
    from nu_exudyn.rigs.full_vehicle import _preload
    from nu_exudyn.vehicle.linear_car import OUTPUTS, LinearCar, effect_inputs
    nu = named_nonuniformity("runout", load_tyre(TYRE), None)
    lc = LinearCar(tyre=TYRE, vehicle=vehicle or _centred_car(),
                   preload=_preload("unloaded") if vehicle is None else None, mf_file=mf_file)
    twin = lc.at_speed(80.0)
    (k, w), = effect_inputs(nu, twin.Omega0_radps, twin.r0_m).items()
    omega = k * twin.Omega0_radps
    y = twin.response(omega, w)
    eta, s = twin.state_response(omega, w)
    fl = lc.car.tyres["fl"]
    alpha = s[2 * list(lc.car.tyres).index("fl") + 1]
    y_wheel = (lc.N.T @ eta)[lc.tyre_columns["fl"][0][1]]
    m_w = sum(m for _, m in fl.masses)
    names = list(OUTPUTS)
    return (y[names.index("Fy")], y[names.index("Fz")], fl.mf.cornering_stiffness(fl.last["Fz_N"]) * alpha,
            m_w * omega ** 2 * y_wheel)


def test_twin_hub_fy_of_runout_is_the_wheels_motion_not_the_static_side_forces(tmp_path):
    """The frequency-domain twin (linearised where the slip angles are zero, so without the loaded car's
    toe): radial runout's order-1 hub Fy with the shipped Magic Formula file and with a copy that has no
    side-force offsets (PHY1, PHY2, PVY1, PVY2) and no camber terms differ by less than 1 % of the hub Fz
    (the static side forces are not its source); in the copy the hub Fy is the tyre's slip-angle response and the
    wheel's lateral inertia, computed here, within 1 % of the hub Fz. With the front guided so that the
    wheel moves straight up (:func:`_guided_front`) the hub Fy falls below 15 % of the shipped car's: the
    first-order suspension kinematics carry the rest; what is left (compliances, second-order geometry) is
    below 2 % of the hub Fz."""
    shipped, fz, _, _ = _twin_runout_fy()
    bare, fz_bare, slip, inertia = _twin_runout_fy(_tir_without(tmp_path, FY_OFFSETS + FY_CAMBER))
    assert abs(shipped) > 0.05 * abs(fz)
    assert abs(bare - shipped) < 0.01 * abs(fz)
    assert abs(bare - slip - inertia) < 0.01 * abs(fz_bare)
    assert min(abs(slip), abs(inertia)) > 0.04 * abs(fz_bare)
    guided, fz_guided, _, _ = _twin_runout_fy(vehicle=_guided_front(_centred_car()))
    assert abs(guided) < 0.15 * abs(shipped)
    assert abs(guided) < 0.02 * abs(fz_guided)


def _runout_run(corner, mf_file=None, vehicle=None):
    from nu_exudyn.models.catalogue import named_nonuniformity
    return _straight(corner, named_nonuniformity("runout", load_tyre(TYRE), None).effects, mf_file=mf_file,
                     vehicle=vehicle)


@pytest.mark.slow
def test_leakage_variants_remove_their_share_and_the_mirror_car_mirrors_it(tmp_path):
    """The nonlinear car, runout on the front left at 80 km/h, against three variants. (1) A tyre without
    side-force offsets and camber terms: the shares that need them (camber, load at zero slip) vanish, the
    hub Fy falls by what they carried (within 1 % of the hub Fz), and what is left -- the wheel's inertia,
    its slip angle and the loaded car's toe -- explains it within 1 % of the hub Fz. (2) The front guided
    so that the wheel moves straight up (:func:`_guided_front`): the hub Fy falls below 30 % of the shipped
    car's (the first-order kinematics carried the rest) and the named shares still explain it within 1 %.
    (3) The mirrored car (the same tyre on the front right): hub Fy -1 times the front left's within 3 %,
    each share mirrored. The twin's hub Fy (no static toe) is the car's within 10 %."""
    left = _leakage_shares(_runout_run("fl"))
    bare_file = _tir_without(tmp_path, FY_OFFSETS + FY_CAMBER)
    bare = _leakage_shares(_runout_run("fl", bare_file), mf_file=bare_file)
    right = _leakage_shares(_runout_run("fr"), corner="fr")
    shares, hub, fz = left
    Fz = abs(fz)
    b_shares, b_hub, b_fz = bare
    for k in ("camber", "load at zero slip (offsets, camber thrust)"):
        assert abs(b_shares[k]) < 1e-3 * Fz, k
    removed = shares["camber"] + shares["load at zero slip (offsets, camber thrust)"]
    assert abs((hub - b_hub) - removed) < 0.01 * Fz
    assert abs(b_hub - sum(b_shares.values())) < 0.01 * Fz
    r_shares, r_hub, r_fz = right
    assert abs(r_fz - fz) < 0.03 * Fz
    assert abs(r_hub + hub) < 0.03 * abs(hub)
    for k, v in shares.items():
        assert abs(r_shares[k] + v) < 0.03 * abs(hub), k
    g_shares, g_hub, g_fz = _leakage_shares(_runout_run("fl", vehicle=_guided_front(_centred_car())))
    assert abs(g_hub) < 0.30 * abs(hub)
    assert abs(g_hub - sum(g_shares.values())) < 0.01 * abs(g_fz)
    twin, _, _, _ = _twin_runout_fy()
    assert abs(twin) == pytest.approx(abs(hub), rel=0.10)
