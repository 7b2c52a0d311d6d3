"""The full car's solved periodic point: the twin start (rigs/full_vehicle_start.py) reaches the periodic
state the equilibrium start reaches, and the rolling equilibria kept on disk (rigs/equilibrium_store.py)
are served only for the inputs they were computed from."""
import shutil

import numpy as np
import pytest

from nu_exudyn.models.catalogue import named_nonuniformity
from nu_exudyn.params.tyre import load_tyre
from nu_exudyn.paths import vehicle_dir
from nu_exudyn.rigs import equilibrium_store as store
from nu_exudyn.rigs import full_vehicle as fv

TYRE = "radial_vehicle"
#: (speed, settling, polish rounds) of the shared equilibrium. Reduced: one low speed with a short
#: equilibrium (the two starts share it, so what it leaves is the same for both); slow: the body-mode
#: speeds with the default equilibrium
REDUCED = ((20.0, 0.3, 1),)
SLOW = ((5.0, fv.EQUILIBRIUM_SETTLE_S, fv.POLISH_ROUNDS), (10.0, fv.EQUILIBRIUM_SETTLE_S, fv.POLISH_ROUNDS),
        (40.0, fv.EQUILIBRIUM_SETTLE_S, fv.POLISH_ROUNDS))
#: the rigid ring on the front left (the twin's solution mapped onto its coordinates, no shooting step):
#: reduced, the top speed (short revolutions; the ring car's Fx 13 % above the twin's there); slow, 20 km/h
RING_REDUCED = ((150.0, fv.EQUILIBRIUM_SETTLE_S, fv.POLISH_ROUNDS),)
RING_SLOW = ((20.0, fv.EQUILIBRIUM_SETTLE_S, fv.POLISH_ROUNDS),)
AMPLITUDE_TOL = 0.01
#: the slow tests' reference: the equilibrium start run to this periodicity (the car's floor at 40 km/h is
#: ~0.14 %): two states each within the 1 % rule of it can be 2 % apart (40 km/h: -0.5 % and +0.6 %)
REFERENCE_TOL = 0.003


def _same_periodic_state(speed_kmh, settle_s, rounds, monkeypatch, tyre_model="single_point", reference=False):
    """Both starts converge to the 1 % rule; the amplitudes (half peak-to-peak and first harmonic) of
    hub Fz and Fx then agree within 1 % (``reference``: each within 1 % of the equilibrium start's run to
    :data:`REFERENCE_TOL`). The twin start needs no more revolutions than the equilibrium's."""
    monkeypatch.setattr(fv, "POLISH_ROUNDS", rounds)
    fv._EQUILIBRIA.clear()
    tyre = load_tyre(TYRE)
    nu = named_nonuniformity("runout", tyre, None)
    old = fv.straight_run(tyre, nu, speed_kmh, settle_s=settle_s, start="equilibrium", tyre_model=tyre_model)
    new = fv.straight_run(tyre, nu, speed_kmh, settle_s=settle_s, start="twin", tyre_model=tyre_model)
    for row in (old, new):
        assert row["converged"] and row["periodicity_error"] <= fv.PERIODIC_TOL
    ref = fv.straight_run(tyre, nu, speed_kmh, settle_s=settle_s, start="equilibrium", tyre_model=tyre_model,
                          tolerance=REFERENCE_TOL) if reference else old
    assert ref["converged"]
    for col in ("Fz_amp_N", "Fx_amp_N", "Fz_h1_N", "Fx_h1_N"):
        assert new[col] == pytest.approx(ref[col], rel=AMPLITUDE_TOL), col
        assert old[col] == pytest.approx(ref[col], rel=AMPLITUDE_TOL), col
    assert new["simulated_s"] <= old["simulated_s"] + 1e-9
    fv._EQUILIBRIA.clear()


@pytest.mark.parametrize("speed_kmh, settle_s, rounds", REDUCED)
def test_twin_start_reaches_the_equilibrium_starts_amplitudes(speed_kmh, settle_s, rounds, monkeypatch):
    _same_periodic_state(speed_kmh, settle_s, rounds, monkeypatch)


@pytest.mark.slow
@pytest.mark.parametrize("speed_kmh, settle_s, rounds", SLOW)
def test_twin_start_reaches_the_equilibrium_starts_amplitudes_slow(speed_kmh, settle_s, rounds, monkeypatch):
    _same_periodic_state(speed_kmh, settle_s, rounds, monkeypatch, reference=True)


@pytest.mark.parametrize("speed_kmh, settle_s, rounds", RING_REDUCED)
def test_ring_twin_start_reaches_the_equilibrium_starts_amplitudes(speed_kmh, settle_s, rounds, monkeypatch):
    _same_periodic_state(speed_kmh, settle_s, rounds, monkeypatch, tyre_model="rigid_ring")


@pytest.mark.slow
@pytest.mark.parametrize("speed_kmh, settle_s, rounds", RING_SLOW)
def test_ring_twin_start_reaches_the_equilibrium_starts_amplitudes_slow(speed_kmh, settle_s, rounds, monkeypatch):
    _same_periodic_state(speed_kmh, settle_s, rounds, monkeypatch, tyre_model="rigid_ring", reference=True)


def test_twin_start_meets_the_constraints(monkeypatch):
    """The start (equilibrium + the twin's periodic part) is projected onto the constraints: Exudyn's
    algebraic equations vanish there to round-off, and the periodic part is really added."""
    import exudyn as exu
    from nu_exudyn.rigs.full_vehicle_start import periodic_start, twin_at_speed
    from nu_exudyn.vehicle.solver import static_settings
    monkeypatch.setattr(fv, "POLISH_ROUNDS", 0)
    fv._EQUILIBRIA.clear()
    tyre = load_tyre(TYRE)
    nu = named_nonuniformity("runout", tyre, None)
    rig = fv.StraightRunRig(tyre, nu, 40.0, settle_s=0.05, start="equilibrium")
    eq, _, _ = rig.start()
    st = periodic_start(eq, rig.car, *twin_at_speed(tyre, "unloaded", 40.0), nu)
    mbs = rig.car.mbs
    mbs.systemData.SetSystemState([list(map(float, x)) for x in st.system], configuration=exu.ConfigurationType.Initial)
    solver = exu.MainSolverStatic()
    solver.InitializeSolver(mbs, static_settings())
    solver.ComputeAlgebraicEquations(mbs, False)
    g = np.array(solver.GetSystemResidual())[solver.GetODE2size() + solver.GetODE1size():]
    assert np.abs(g).max() < 1e-10
    moved = np.abs(np.asarray(st.system[0]) - np.asarray(eq.system[0])).max()
    assert moved > 1e-5          # ~0.1-1 mm for 0.9 mm runout
    fv._EQUILIBRIA.clear()


def _count_runs(monkeypatch):
    from nu_exudyn.vehicle.rolling_car import RollingCar
    calls = []
    real = RollingCar.run

    def counted(self, *a, **k):
        calls.append(1)
        return real(self, *a, **k)
    monkeypatch.setattr(RollingCar, "run", counted)
    return calls


def test_rolling_equilibrium_is_kept_on_disk_and_invalidated_by_its_inputs(tmp_path, monkeypatch):
    """Computed once into the cache folder, served from it by a fresh process (the in-memory copy
    cleared), and computed again when the tyre file changes (a copy edited by one comment line)."""
    tyre_file = tmp_path / "radial_copy.toml"
    shutil.copyfile(vehicle_dir() / "tyres" / f"{TYRE}.toml", tyre_file)
    cache = tmp_path / "cache"
    monkeypatch.setattr(fv, "POLISH_ROUNDS", 0)
    calls = _count_runs(monkeypatch)
    fv._EQUILIBRIA.clear()
    speed, settle = 30.0, 0.02
    first = fv.rolling_equilibrium(speed, "unloaded", str(tyre_file), "single_point", settle, cache_dir=cache)
    computed = len(calls)
    assert computed and len(list((cache / store.SUBDIR).rglob("*.npz"))) == 1
    fv._EQUILIBRIA.clear()                      # a new process: memory empty, disk kept
    again = fv.rolling_equilibrium(speed, "unloaded", str(tyre_file), "single_point", settle, cache_dir=cache)
    assert len(calls) == computed
    for a, b in zip(first[0].system, again[0].system):
        np.testing.assert_array_equal(a, b)
    assert first[0].tyres == again[0].tyres and first[0].drive == again[0].drive and first[1:] == again[1:]
    # the twin's matrices at the speed beside it: served from disk without a linearisable car
    from nu_exudyn.rigs import full_vehicle_start as fs
    parts = fv.equilibrium_parts(speed, "unloaded", str(tyre_file), "single_point", settle)
    fs._TWINS.clear()
    twin, N = fs.twin_at_speed(str(tyre_file), "unloaded", speed, parts, cache_dir=cache)
    fs._TWINS.clear()
    monkeypatch.setattr(fs, "linear_car", lambda *a: pytest.fail("built the linear car again"))
    twin2, N2 = fs.twin_at_speed(str(tyre_file), "unloaded", speed, parts, cache_dir=cache)
    np.testing.assert_array_equal(twin.Kn, twin2.Kn)
    np.testing.assert_array_equal(N, N2)
    assert twin2.Omega0_radps == twin.Omega0_radps
    fs._TWINS.clear()
    # another speed or settling time is another key
    fv._EQUILIBRIA.clear()
    fv.rolling_equilibrium(speed + 1.0, "unloaded", str(tyre_file), "single_point", settle, cache_dir=cache)
    assert len(calls) == 2 * computed
    # an edited tyre file: recomputed, never the stale entry
    tyre_file.write_text(tyre_file.read_text() + "\n# edited\n")
    fv._EQUILIBRIA.clear()
    fv.rolling_equilibrium(speed, "unloaded", str(tyre_file), "single_point", settle, cache_dir=cache)
    assert len(calls) == 3 * computed
    fv._EQUILIBRIA.clear()


def test_equilibrium_key_reads_every_input(tmp_path):
    """The key moves with each file it reads (vehicle, damper curve, Magic-Formula), the step, the settling and
    the code; an entry recorded for other parts, or damaged, is not served."""
    from nu_exudyn.vehicle.rolling_car import CarState
    files = {}
    for name, src in (("vehicle", vehicle_dir() / "bmw_e39.toml"),
                      ("mf", vehicle_dir() / "tyres" / "Sedan_Pac02Tire.tir"),
                      ("damper", vehicle_dir() / "dampers" / "front_mcpherson.csv")):
        files[name] = tmp_path / src.name
        shutil.copyfile(src, files[name])
    tyre = load_tyre(TYRE)

    def parts(**change):
        args = dict(speed_kmh=10.0, case="unloaded", tyre_params=tyre, tyre_model="single_point", settle_s=4.0,
                    step_s=1e-3, vehicle_file=files["vehicle"], mf_file=files["mf"], damper_files=[files["damper"]])
        args.update(change)
        return store.key_parts(**args)
    base = parts()
    keys = {store.key_of(base)}
    for change in ({"step_s": 5e-4}, {"settle_s": 3.0}, {"speed_kmh": 10.5}, {"tyre_model": "rigid_ring"}):
        keys.add(store.key_of(parts(**change)))
    for name in ("vehicle", "mf", "damper"):
        files[name].write_text(files[name].read_text() + "\n")
        keys.add(store.key_of(parts()))
    assert len(keys) == 8
    assert base["code"] == store.code_hash() and len(base["code"]) == 16
    state = CarState(system=(np.arange(3.0), np.ones(3), np.zeros(0)), tyres={"fl": (0.1, 0.2)}, drive=None)
    root = tmp_path / "eq"
    path = store.save(root, base, state, 8.0, 4.0, 1.5)
    got = store.load(root, base)
    assert got[1:] == (8.0, 4.0, 1.5) and got[0].tyres == {"fl": (0.1, 0.2)} and got[0].drive is None
    path.write_bytes(path.read_bytes()[:40])          # a cut file
    assert store.load(root, base) is None


def test_twin_map_puts_each_twin_coordinate_on_its_own_node():
    """The ring car (rigid ring on the front left: a ring body and its spin besides) against the twin's
    single-point car, built independently: every twin coordinate lands on the ring car's node of the
    same name, and the ring follows its rim. Checked on physical values: the twin car's initial state
    (every body at its standing position, moving at V) mapped onto the ring car is the ring car's own
    initial state, but for the ring's static lift; the spins by label (all start at angle 0)."""
    from nu_exudyn.rigs.full_vehicle_start import TwinMap, _preload, twin_car
    from nu_exudyn.vehicle.rolling_car import RollingCar
    tyre = load_tyre(TYRE)
    twin = twin_car(tyre, "unloaded")
    ring = RollingCar(case="unloaded", tyre=tyre, preload=_preload("unloaded"), tyre_models={"fl": "rigid_ring"})
    m = TwinMap(ring, twin)
    V = 10.0
    for car in (twin, ring):
        car._set_initial_state(V)
    q_twin = np.array(twin.mbs.systemData.GetODE2Coordinates())
    q_ring = np.array(ring.mbs.systemData.GetODE2Coordinates())
    assert q_ring.size == q_twin.size + 8           # the ring body (7) and its spin (1)
    fl = ring.tyres["fl"]
    ring_z = ring.mbs.GetNodeODE2Index(fl.contact.node) + 2
    lift = fl.body.static_lift(ring.settled["fl_load_N"])
    expected = q_ring.copy()
    expected[ring_z] -= lift
    np.testing.assert_allclose(m.onto_car(q_twin), expected, atol=1e-12)
    # the ring node really is at a wheel's place: the front-left wheel's, not another body's
    wheel = ring.mbs.GetNodeODE2Index(fl.rim.node)
    np.testing.assert_allclose(q_ring[ring_z - 2:ring_z - 2 + 7] - [0, 0, lift, 0, 0, 0, 0],
                               q_ring[wheel:wheel + 7], atol=1e-12)
    labels = m.onto_car(np.arange(q_twin.size))
    for name, t in ring.tyres.items():
        spin = twin.mbs.GetNodeODE2Index(twin.tyres[name].spin_node)
        assert labels[ring.mbs.GetNodeODE2Index(t.rim.spin_node)] == spin
        assert labels[ring.mbs.GetNodeODE2Index(t.spin_node)] == spin     # the ring spin: its rim's
    x = np.random.default_rng(1).normal(size=q_twin.size)
    np.testing.assert_array_equal(m.onto_twin(m.onto_car(x)), x)
    # the contact-law tyre's deflection carries the same Fx on the ring's residual stiffness
    assert m.slip_scale[0] == pytest.approx(twin.tyres["fl"].law.constants.CFx / fl.law.constants.CFx)
    assert m.slip_scale[0] < 0.9 and np.all(m.slip_scale[2:] == 1.0)


def test_ring_start_carries_the_steady_hub_force_from_its_first_revolution(monkeypatch):
    """Rigid ring on the front left, 0.9 mm runout at 20 km/h (order 1 at 2.9 Hz, far below the ring's
    ~80 Hz): the first revolution from the twin's solution mapped onto the ring car already has the hub
    Fz and Fx amplitudes (half peak-to-peak) of the single-point twin within 5 % (the ring car's steady
    state is within 1 % of it there), where the first revolution from the bare equilibrium is off by
    more than half."""
    import math
    from nu_exudyn.rigs.full_vehicle_start import twin_at_speed
    from nu_exudyn.vehicle.linear_car import OUTPUTS, effect_inputs
    monkeypatch.setattr(fv, "POLISH_ROUNDS", 1)
    monkeypatch.setattr(fv, "BODY_SHOOTING_STEPS", 0)      # the start itself, not a shot from it
    fv._EQUILIBRIA.clear()
    tyre = load_tyre(TYRE)
    nu = named_nonuniformity("runout", tyre, None)
    speed = 20.0
    twin, _ = twin_at_speed(tyre, "unloaded", speed)
    phi = np.linspace(0.0, 2 * math.pi, 721)
    expected = {}
    for name in ("Fz", "Fx"):
        y = sum(np.imag(twin.response(k * twin.Omega0_radps, w)[list(OUTPUTS).index(name)] * np.exp(1j * k * phi))
                for k, w in effect_inputs(nu, twin.Omega0_radps, twin.r0_m).items())
        expected[name] = np.ptp(y) / 2
    first = {}
    for start in ("equilibrium", "twin"):
        rig = fv.StraightRunRig(tyre, nu, speed, settle_s=0.3, tyre_model="rigid_ring", start=start)
        x0, _, Omega = rig.start()
        T = 2 * math.pi / Omega
        res = rig.run(T, x0, T)
        first[start] = {name: np.ptp(res[f"hub_{name}_N"]) / 2 for name in expected}
    for name in expected:
        assert first["twin"][name] == pytest.approx(expected[name], rel=0.05), name
        assert abs(first["equilibrium"][name] / expected[name] - 1.0) > 0.5, name
    fv._EQUILIBRIA.clear()
