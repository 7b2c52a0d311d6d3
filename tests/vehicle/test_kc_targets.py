"""kc-front / kc-rear study output against Tables 3.1 / 3.2 (+-15 %) and the section 3.2 aims (signs)."""
import math

import pytest

from nu_exudyn.rigs.kc import run_kc, kc_curves, COLUMNS

COMMON = ["bounce stiffness", "roll stiffness", "lateral stiffness", "longitudinal stiffness",
          "toe-in per braking force", "steering compliance under Mz"]
# the wanted lateral compliance steer (p. 27): toe-out at the front, toe-in at the rear (inward force)
TABLES = {"front": ("Table 3.1", COMMON + ["toe-out per lateral force"]),
          "rear": ("Table 3.2", COMMON + ["toe-in per lateral force"])}
ENTRIES = [(axle, q) for axle, (_, quantities) in TABLES.items() for q in quantities]


@pytest.fixture(scope="module")
def tables():
    return {axle: run_kc(axle, quick=True) for axle in TABLES}


def _value(df, quantity):
    return float(df[df["quantity"] == quantity]["value"].iloc[0])


@pytest.mark.parametrize("axle", sorted(TABLES))
def test_columns(tables, axle):
    df = tables[axle]
    assert list(df.columns) == COLUMNS
    assert set(TABLES[axle][1]) <= set(df["quantity"])


@pytest.mark.parametrize("axle, quantity", ENTRIES)
def test_table_value_within_15_percent(tables, axle, quantity):
    df = tables[axle]
    row = df[df["quantity"] == quantity].iloc[0]
    assert TABLES[axle][0] in row["target_source"]
    # positive values are the thesis's wanted directions (p. 27: toe-out / toe-in under an inward lateral
    # force at the front / rear, toe-in under braking), so a sign error fails here too
    assert row["value"] > 0
    assert row["value"] == pytest.approx(row["target"], rel=0.15)


@pytest.mark.parametrize("axle", sorted(TABLES))
def test_kinematics_go_the_thesis_way(tables, axle):
    """Section 3.2 (p. 27): negative camber and rearward wheel motion during jounce; at the front toe-out
    during bounce."""
    df = tables[axle]
    assert _value(df, "camber per bounce travel") < 0
    assert _value(df, "longitudinal per bounce travel") < 0
    if axle == "front":
        assert _value(df, "toe-in per bounce travel") < 0


def test_curves_start_at_the_design_state():
    c = kc_curves("front", quick=True)
    assert set(c["test"]) == {"bounce", "roll", "lateral", "longitudinal", "turning"}
    design = c[c["load"] == 0.0]
    assert (design[["x_mm", "y_mm", "z_mm", "toe_in_deg", "camber_deg"]].abs().to_numpy() < 1e-9).all()
    bounce = c[c["test"] == "bounce"].sort_values("load")
    assert bounce["z_mm"].is_monotonic_increasing
    assert all(math.isfinite(v) for v in c["toe_in_deg"])


def test_front_study_carries_the_ackermann_curve_and_share(tables):
    """Fig. 3.6: per rack travel outer < inner < ideal inner (some, not complete, Ackermann), and the
    share row answers the thesis's 'around 50 percent' (p. 23) with a computed value."""
    df = tables["front"]
    ack = df[df["test"] == "ackermann"]
    angle = {q: v for q, v in zip(ack["quantity"], ack["value"])}
    travels = [q.split("at rack ")[1] for q in angle if q.startswith("outer")]
    assert len(travels) >= 5
    for at in travels:
        assert angle[f"outer wheel steer angle at rack {at}"] < angle[f"inner wheel steer angle at rack {at}"] \
            < angle[f"ideal inner wheel steer angle at rack {at}"]
    share = ack[ack["quantity"] == "Ackermann share"].iloc[0]
    assert share["target"] == 50 and "Fig. 3.6" in share["target_source"]
    assert 0 < share["value"] < 100
    ratio = ack[ack["quantity"] == "overall steering ratio"].iloc[0]
    assert "Table A.2" in ratio["target_source"]
