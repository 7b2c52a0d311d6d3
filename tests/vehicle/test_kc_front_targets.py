"""kc-front study output against Table 3.1 (+-15 %) and the section 3.2 aims (signs)."""
import math

import pytest

from nu_exudyn.rigs.kc import run_kc, kc_curves, COLUMNS

TABLE_3_1 = ["bounce stiffness", "roll stiffness", "lateral stiffness", "toe-out per lateral force",
             "longitudinal stiffness", "toe-in per braking force", "steering compliance under Mz"]


@pytest.fixture(scope="module")
def table():
    return run_kc("front", quick=True)


def test_columns(table):
    assert list(table.columns) == COLUMNS
    assert set(TABLE_3_1) <= set(table["quantity"])


@pytest.mark.parametrize("quantity", TABLE_3_1)
def test_table_3_1_within_15_percent(table, quantity):
    row = table[table["quantity"] == quantity].iloc[0]
    assert "Table 3.1" in row["target_source"]
    # positive values are the thesis's wanted directions (toe-out under an inward lateral force,
    # toe-in under braking, p. 27), so a sign error fails here too
    assert row["value"] > 0
    assert row["value"] == pytest.approx(row["target"], rel=0.15)


def _value(table, quantity):
    return float(table[table["quantity"] == quantity]["value"].iloc[0])


def test_front_kinematics_go_the_thesis_way(table):
    """Section 3.2 (p. 27): negative camber and rearward wheel motion during jounce."""
    assert _value(table, "camber per bounce travel") < 0
    assert _value(table, "longitudinal per bounce travel") < 0


def test_curves_start_at_the_design_state():
    c = kc_curves("front", quick=True)
    assert set(c["test"]) == {"bounce", "roll", "lateral", "longitudinal", "turning"}
    design = c[c["load"] == 0.0]
    assert (design[["x_mm", "y_mm", "z_mm", "toe_in_deg", "camber_deg"]].abs().to_numpy() < 1e-9).all()
    bounce = c[c["test"] == "bounce"].sort_values("load")
    assert bounce["z_mm"].is_monotonic_increasing
    assert all(math.isfinite(v) for v in c["toe_in_deg"])
