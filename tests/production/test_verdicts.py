"""The verdicts' parts against hand computations: metric names, the peak-to-peak of summed orders, the
limits file (every limit has its source), the confusion cells, the rim record."""
import math

import numpy as np
import pytest

from nu_exudyn.errors import InputError
from nu_exudyn.production.mounting import read_rim, rule_angle
from nu_exudyn.production.verdicts import (confusion, customer_limits, load_customer_limits, metric_parts,
                                           parse_limit, synthesised_pp)


def test_metric_names_carry_their_unit():
    assert metric_parts("hub_Fz_pp_N")[1] is None
    assert metric_parts("rack_ay_rel_h2_pp_mps2")[1] == 2
    for bad in ("hub_Fz_pp_mps2", "hub_Fz_pp", "wheel_Fz_pp_N", "hub_Fz_h0_pp_N"):
        with pytest.raises(InputError):
            metric_parts(bad)
    with pytest.raises(InputError, match="positive"):
        parse_limit("hub_Fz_pp_N=-3")


def test_peak_to_peak_of_summed_orders():
    assert synthesised_pp(np.array([3.0 + 4.0j]), [1]) == pytest.approx(10.0, rel=1e-3)   # 128 samples a turn
    # orders 1 and 3: brute force on a fine grid
    Y = np.array([1.0 * np.exp(0.3j), 0.4 * np.exp(-1.2j)])
    phi = np.linspace(0, 2 * math.pi, 20001)
    x = np.sin(phi + 0.3) + 0.4 * np.sin(3 * phi - 1.2)
    assert synthesised_pp(Y, [1, 3]) == pytest.approx(np.ptp(x), rel=5e-3)


def test_every_default_limit_has_a_source_and_the_command_line_adds(tmp_path):
    limits = load_customer_limits()
    assert limits and all(lim.source and lim.limit > 0 for lim in limits.values())
    assert customer_limits(["hub_Fz_pp_N=150"])["hub_Fz_pp_N"].limit == 150.0
    bad = tmp_path / "limits.toml"
    bad.write_text("[hub_Fz_pp_N]\nlimit = 180.0\n")
    with pytest.raises(InputError, match="source"):
        load_customer_limits(bad)


def test_confusion_cells():
    c = confusion([True, True, False, False, True], [True, False, True, False, True])
    assert c == {"passed_and_fine": 2, "passed_but_would_shake": 1, "scrapped_but_fine": 1,
                 "scrapped_and_would_shake": 1}


def test_rim_record_and_the_marking_rule(tmp_path):
    good = tmp_path / "rim.csv"
    good.write_text("H1RR_mm,H1RR_phase_deg\n0.4,30\n")
    rim = read_rim(good)
    assert rim.runout_m[0, 0] == pytest.approx(0.2e-3 * np.exp(1j * math.radians(30)))
    # the rule: tyre H1 high point (psi = 90 deg - arg F) onto the rim's low point (phi = -90 deg - arg R)
    F = np.exp(1j * math.radians(10))
    alpha = rule_angle(np.array([F]), np.array([rim.runout_m[0, 0]]))[0]
    assert math.degrees(alpha) % 360 == pytest.approx((-90 - 30 - (90 - 10)) % 360)
    for text, field in (("H1RR_mm\n0.4\n", "H1RR_phase_deg"), ("H1RR_mm,H1RR_phase_deg,foo\n0.4,3,1\n", "foo"),
                        ("H1RR_mm,H1RR_phase_deg\n0.4,30\n0.2,10\n", "tyre_id")):
        bad = tmp_path / "bad.csv"
        bad.write_text(text)
        with pytest.raises(InputError, match=field):
            read_rim(bad)
