"""The steering-wheel rig (issue 17 item 3): the twin's held-wheel rack force (from its rack acceleration
and the compliance) against the nonlinear car's (from the rack's equation of motion), and the hand-arm
values against the ISO 5349-1 weighting applied here."""
import math

import pytest

from nu_exudyn.analysis import iso5349
from nu_exudyn.rigs.steering_wheel import RIM_RADIUS_M, hand_arm


def test_hand_arm_values_weight_each_order():
    got = hand_arm({1: 2.0, 2: 1.0}, 10.0)
    a1, a2 = RIM_RADIUS_M * 2.0, RIM_RADIUS_M * 1.0
    assert got["sw_rim_rms_mps2"] == pytest.approx(math.sqrt((a1 ** 2 + a2 ** 2) / 2))
    w1, w2 = (float(iso5349.magnitude(f)) for f in (10.0, 20.0))
    assert got["sw_rim_Wh_rms_mps2"] == pytest.approx(math.sqrt(((w1 * a1) ** 2 + (w2 * a2) ** 2) / 2))


@pytest.mark.slow
def test_twin_rack_force_is_the_nonlinear_cars_with_the_wheel_held():
    """Radial runout 0.9 mm at 80 km/h (the wheel-hop speed, the largest response): the two models of
    the held-wheel rack force agree within 5 % in the first order."""
    from nu_exudyn.models.catalogue import named_nonuniformity
    from nu_exudyn.params.tyre import load_tyre
    from nu_exudyn.rigs.steering_wheel import car_point, twin_rows
    nu = named_nonuniformity("runout", load_tyre("radial_vehicle"), None)
    car = car_point("radial_vehicle", nu, 80.0, "held")
    twin = twin_rows("radial_vehicle", nu, [80.0], "held")[0]
    assert car.get("status", "ok") == "ok"
    assert car["rack_force_h1_N"] > 10.0
    assert twin["rack_force_h1_N"] == pytest.approx(car["rack_force_h1_N"], rel=0.05)


@pytest.mark.slow
def test_released_wheel_twin_is_the_nonlinear_cars():
    """Radial runout at 80 km/h with the steering wheel released: the twin's first-order steering-wheel
    acceleration and rack force (eq. 3.1 on its rack motion) within 10 % of the nonlinear car's."""
    from nu_exudyn.models.catalogue import named_nonuniformity
    from nu_exudyn.params.tyre import load_tyre
    from nu_exudyn.rigs.steering_wheel import car_point, twin_rows
    nu = named_nonuniformity("runout", load_tyre("radial_vehicle"), None)
    car = car_point("radial_vehicle", nu, 80.0, "free")
    twin = twin_rows("radial_vehicle", nu, [80.0], "free")[0]
    assert car.get("status", "ok") == "ok", car.get("error")
    for k in ("sw_acc_h1_radps2", "rack_force_h1_N"):
        assert twin[k] == pytest.approx(car[k], rel=0.10), k
