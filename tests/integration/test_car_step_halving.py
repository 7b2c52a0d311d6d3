"""The full car's step from the physics (rigs/full_vehicle.car_step, issue 15 item 3): halving it moves
the hub force amplitudes by < 2 % for every catalogue non-uniformity type at 10, 40, 80 and 150 km/h, on
the single-point tyre and on the rigid ring.

The grid is ``slow`` (``pytest -m slow -k step_halving``); its reduced forms in the default run are
tests/integration/test_rolling_car.py::test_step_halving_runout_80kmh (runout at 80 km/h) and
:func:`test_ring_car_step_halving_where_its_modes_are_not_excited` (the ring at 10 km/h).
"""
import pytest

from nu_exudyn.models.catalogue import named_nonuniformity
from nu_exudyn.params.tyre import load_tyre
from nu_exudyn.rigs.full_vehicle import FORCE_FLOOR_N, MAX_STEP_S, car_step, straight_run

TYRE = "radial_vehicle"
TYPES = ("runout", "stiffness", "peak", "harmonic", "runout+stiffness")


def test_step_from_the_physics():
    """The step resolves the profile's highest significant order, the highest mode and the tyre's lag
    time, at most 2 ms."""
    T = 0.0453                                      # one revolution at 150 km/h
    assert car_step(0.68, 1, 15.0) == MAX_STEP_S == 2e-3             # 10 km/h: nothing binds below the cap
    assert car_step(T, 2, 15.0) == pytest.approx(T / 2 / 16)         # order 2 at 150 km/h
    assert car_step(T, 1, 15.0, 0.1416 / 41.67) == pytest.approx(0.1416 / 41.67 / 8)
    assert car_step(T, 21, 15.0) == pytest.approx(T / 21 / 16)        # the 'peak' bump's 21 orders
    assert car_step(T, 21, 80.0) == pytest.approx(T / 21 / 25)        # ... exciting the ring's modes
    # the rigid ring's in-plane mode (80 Hz) where the excitation reaches half of it, else the wheel hop's
    assert car_step(0.68, 1, 80.0) == MAX_STEP_S                      # runout at 10 km/h: 1.5 Hz
    assert car_step(0.68, 30, 80.0) == pytest.approx(1 / 80.0 / 20)   # order 30 at 10 km/h: 44 Hz
    assert car_step(0.68, 27, 80.0) == pytest.approx(0.68 / 27 / 16)  # 39.7 Hz: below half the mode
    assert car_step(T, 1, 15.0, body_s=2e-4) == 2e-4                  # the tyre body's staggering bound
    V = 5 / 3.6                 # walking speed: the spin-slip loop (Fx's spin dependence implicit) sets no bound
    assert car_step(1.36, 1, 15.0, 0.1416 / V) == MAX_STEP_S


def _halving(name, speed_kmh, tyre_model="single_point"):
    tyre = load_tyre(TYRE)
    nonuni = named_nonuniformity(name, tyre, None)
    coarse = straight_run(tyre, nonuni, speed_kmh, tyre_model=tyre_model)
    fine = straight_run(tyre, nonuni, speed_kmh, tyre_model=tyre_model, step_s=coarse["step_s"] / 2)
    return coarse, fine


def test_ring_car_step_halving_where_its_modes_are_not_excited():
    """Reduced form for the rigid ring on the car: runout at 10 km/h excites 1.5 Hz, far below the ring's
    ~80 Hz modes, so the car steps at the cap, 2 ms (not the mode rule's 0.625 ms); halving that moves the hub
    force amplitudes by < 2 % (the slow grid below runs every type at 10, 40, 80 and 150 km/h)."""
    coarse, fine = _halving("runout", 10.0, "rigid_ring")
    assert coarse["step_s"] == MAX_STEP_S
    for k in ("Fx_amp_N", "Fz_amp_N"):
        assert fine[k] == pytest.approx(coarse[k], rel=0.02), k


@pytest.mark.slow
@pytest.mark.parametrize("speed_kmh", (10.0, 40.0, 80.0, 150.0))
@pytest.mark.parametrize("name", TYPES)
@pytest.mark.parametrize("tyre_model", ("single_point", "rigid_ring"))
def test_step_halving_moves_the_car_amplitudes_little(name, speed_kmh, tyre_model):
    coarse, fine = _halving(name, speed_kmh, tyre_model)
    for run in (coarse, fine):
        assert run["converged"], (run["step_s"], run["periodicity_error"], run["simulated_s"], run["solve_jumps"])
    for k in ("Fx_amp_N", "Fz_amp_N"):
        # an amplitude below the car's force floor is flat for its rule (stiffness at 10 km/h: Fx 0.4 N),
        # so 2 % of it is not resolved: 2 % of half the floor then
        scale = max(coarse[k], FORCE_FLOOR_N / 2)
        assert abs(fine[k] - coarse[k]) <= 0.02 * scale, (k, coarse["step_s"], coarse[k], fine[k])
