"""Ackermann share of the front geometry (Fig. 3.6), computed from the K&C rig, against independent checks."""
import math

import numpy as np
import pytest
from thesis_eqs import linkage_steering_ratio

from nu_exudyn.params.vehicle import load_vehicle
from nu_exudyn.rigs.kc import ackermann_curve, ackermann_share, ideal_inner_angle


def test_ideal_inner_angle_from_the_turn_centre():
    """Independent construction: the outer (right) wheel's normal meets the rear-axle line at the turn
    centre; the inner wheel's normal must pass through it too."""
    L, t = 2.83, 1.516
    for outer_deg in (1.0, 10.0, 30.0):
        outer = math.radians(outer_deg)
        y_centre = -t / 2 + L / math.tan(outer)          # on the line x = -L, y left
        inner = math.atan2(L, y_centre - t / 2)
        assert ideal_inner_angle(outer, L, t) == pytest.approx(inner, rel=1e-12)
        # limit cases of the share: parallel steering 0, complete Ackermann 1
        assert ackermann_share(outer, outer, L, t) == pytest.approx(0.0, abs=1e-12)
        assert ackermann_share(outer, inner, L, t) == pytest.approx(1.0, rel=1e-12)
    # a zero track needs no difference
    assert ideal_inner_angle(0.3, L, 0.0) == pytest.approx(0.3, rel=1e-12)


@pytest.fixture(scope="module")
def car():
    return load_vehicle()


@pytest.fixture(scope="module")
def curve(car):
    return ackermann_curve(car, rack_m=(0.002, 0.02, 0.04, 0.06))


def test_small_angle_steering_ratio_from_the_linkage(car, curve):
    """Linear kinematics written out from the hardpoints (tests/thesis_eqs.py), independent of the rig."""
    ratio = linkage_steering_ratio(car)
    first = curve.iloc[0]
    left_ratio = math.radians(first["steering_wheel_deg"]) / math.radians(first["inner_deg"])
    assert left_ratio == pytest.approx(ratio, rel=0.02)


def test_tuned_pinion_gives_the_table_a2_steering_ratio(car, curve):
    """The tuned pinion radius (vehicle/bmw_e39.toml [front.tuned]) makes the small-angle ratio of the
    linkage, written out from the hardpoints, Table A.2's 18.3 within 1 %."""
    assert linkage_steering_ratio(car) == pytest.approx(car.global_.steer_ratio, rel=0.01)
    assert curve.iloc[0]["steering_ratio"] == pytest.approx(car.global_.steer_ratio, rel=0.01)


def test_ackermann_excess_grows_with_the_steer_angle(curve):
    big = curve.iloc[1:]
    assert (big["inner_deg"] > big["outer_deg"]).all()
    assert (np.diff(big["inner_deg"] - big["outer_deg"]) > 0).all()
    assert ((big["ackermann_share"] > 0.0) & (big["ackermann_share"] < 1.0)).all()
    # the rack travel is what the held steering wheel gives through the gear (no rack force at the
    # symmetric static pad loads)
    assert np.allclose(curve["rack_travel_mm"], [2.0, 20.0, 40.0, 60.0], rtol=2e-3)
