"""Study kinds: every study's kind is registered; its report part comes from its declaration and the
HTML puts it there; the pipeline hands a study the tables it depends on through --cache-dir and
--no-cache; resonances are typed records with one crossing-speed formula."""
from html.parser import HTMLParser
import math

import pandas as pd
import pytest

from nu_exudyn.analysis.wheel_orders import Resonance, crossing_speed_kmh, find, order_frequency_hz, resonance_scalars
from nu_exudyn.cli import main
from nu_exudyn.pipeline.cache import cache_key
from nu_exudyn.report.structure import TITLES, part_of
from nu_exudyn.studies import STUDIES
from nu_exudyn.studies.kinds import KINDS, kind_of
import nu_exudyn.studies.kinds.campbell as campbell_kind
import nu_exudyn.studies.kinds.chapter5 as chapter5_kind

CH5 = ("ch5-runout", "ch5-stiffness", "ch5-peak", "ch5-harmonic", "ch5-phase")


def test_every_study_has_a_registered_kind_and_a_known_part():
    for s in STUDIES.values():
        kind = kind_of(s)
        assert kind is KINDS[s.kind]
        assert kind.part(s) in TITLES, s.name
        assert hash(s) == hash(s) and s == STUDIES[s.name]       # still frozen, hashable data


@pytest.mark.parametrize("name", ["ch5-runout", "ch5-peak", "ch5-accelerations"])
def test_chapter5_studies_are_in_the_chapter5_part(name):
    assert part_of(STUDIES[name])[0] == "chapter-5"


class Parts(HTMLParser):
    """study section id -> the id of the <h2 class="part"> it follows."""

    def __init__(self):
        super().__init__()
        self.part, self.where = None, {}

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "h2":
            self.part = a.get("id", "")
        elif tag == "section" and a.get("id", "").startswith("study-"):
            self.where[a["id"][len("study-"):]] = self.part


def test_html_places_each_study_in_its_declared_part(quick_report):
    out, _ = quick_report
    p = Parts()
    p.feed((out / "index.html").read_text())
    assert set(p.where) == set(STUDIES)
    for name, study in STUDIES.items():
        assert p.where[name] == f"part-{kind_of(study).part(study)}", name


# --- dependencies through the pipeline -----------------------------------------------------------

@pytest.fixture
def cheap_points(monkeypatch):
    """The chapter-5 point and the Campbell eigen-analysis replaced by closed forms; returns the list of
    what was simulated (so the test sees what ran and what came from the cache)."""
    ran = []

    def point(tyre, p):
        model, tm, name, phase, v = p
        ran.append(("ch5", p))
        amp = 180.0 * (1.0 + (model != "fixed_axle") * 0.1 * math.exp(-((v - 80.0) / 20.0) ** 2))
        return {"Fx_pp_N": amp, "Fz_pp_N": 2 * amp, "Fx_amp_N": amp / 2, "Fz_amp_N": amp, "lift_off": False,
                "contact_Fz_min_N": 3000.0}

    def campbell(study, params, tyre=None):
        ran.append(("campbell", study.name))
        rows = [{"model": m, "tyre_model": tm, "mode": mode, "order": 1, "status": "ok", "error": "",
                 "freq_hz": f, "speed_kmh": crossing_speed_kmh(f, 1, 0.3), "re_m": 0.3, "in_range": True}
                for m, tm in (("quarter_car", "single_point"), ("full_vehicle", "point_spring"))
                for mode, f in (("bounce", 1.2), ("wheel hop", 12.0))]
        return pd.DataFrame(rows)

    monkeypatch.setattr(chapter5_kind, "chapter5_point", point)
    monkeypatch.setattr(campbell_kind, "run_campbell", campbell)
    return ran


def _conclusions(tmp_path, *extra):
    return main(["study", "conclusions", "--quick", "--jobs", "1", "--out", str(tmp_path / "out"),
                 "--cache-dir", str(tmp_path / "X"), *extra])


def _entries(root):
    return sorted(p.parent.name for p in root.rglob("meta.json"))


def test_conclusions_reads_and_writes_its_dependencies_only_under_cache_dir(tmp_path, monkeypatch, cheap_points):
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("NU_EXUDYN_CACHE", raising=False)
    assert _conclusions(tmp_path) == 0
    assert {n for k, n in cheap_points if k == "campbell"} == {"campbell"}
    deps = [STUDIES[n] for n in (*CH5, "campbell", "conclusions")]
    assert _entries(tmp_path / "X") == sorted(cache_key(s, True)[0] for s in deps)
    # nothing anywhere else: no default cache beside --out, none in the working folder
    assert [p for p in tmp_path.rglob("meta.json") if (tmp_path / "X") not in p.parents] == []
    assert not (tmp_path / ".nu_cache").exists()
    ran = len(cheap_points)
    assert _conclusions(tmp_path) == 0
    assert len(cheap_points) == ran, "a second run simulated: the dependencies were not read from --cache-dir"
    table = pd.read_csv(tmp_path / "out" / "conclusions" / "data.csv")
    assert len(table) and set(table["verdict"]) <= {"holds", "does not hold", "not evaluated"}


def test_no_cache_simulates_the_dependencies_again(tmp_path, monkeypatch, cheap_points):
    monkeypatch.chdir(tmp_path)
    assert _conclusions(tmp_path) == 0
    first = list(cheap_points)
    assert _conclusions(tmp_path, "--no-cache") == 0
    assert cheap_points[len(first):] == first          # every dependency point again, nothing else


def test_run_study_hands_dependencies_to_the_kind_without_a_pipeline(cheap_points):
    """studies.run_study alone (the in-process mapper) runs what a study depends on and passes it in."""
    from nu_exudyn.studies.run import run_study
    given = {n: None for n in CH5}
    seen = {}
    kind = KINDS["conclusions"]

    def capture(study, params, ctx):
        seen.update(ctx.inputs)
        return pd.DataFrame({"status": ["ok"], "error": [""]})
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(kind, "run", capture)
        run_study(STUDIES["conclusions"], quick=True, inputs=given)
    assert set(seen) == {*CH5, "campbell"} and all(seen[n] is None for n in CH5)
    assert list(seen["campbell"]["mode"]) == ["bounce", "wheel hop"] * 2     # simulated, not given


# --- typed resonance records --------------------------------------------------------------------

def test_crossing_speed_is_where_the_order_line_meets_the_mode():
    re_m, f = 0.31, 13.7
    for n in (1, 2, 3, 4):
        v = crossing_speed_kmh(f, n, re_m)
        # independent: the wheel turns V / (2 pi re) times a second; order n excites n times that
        assert n * (v / 3.6) / (2 * math.pi * re_m) == pytest.approx(f, rel=1e-12)
        assert order_frequency_hz(v, n, re_m) == pytest.approx(f, rel=1e-12)


def test_resonance_records_round_trip_and_give_a_derived_scalar_view():
    r = Resonance("quarter_car", "rigid_ring", "wheel hop", 12.5, 0.3, 0.21)
    assert Resonance.from_dict(r.as_dict()) == r
    assert r.as_dict()["order1_speed_kmh"] == pytest.approx(2 * math.pi * 12.5 * 0.3 * 3.6)
    flat = resonance_scalars([r])
    assert flat == {"quarter_car_rigid_ring_wheel_hop_hz": 12.5,
                    "quarter_car_rigid_ring_wheel_hop_order1_speed_kmh": pytest.approx(r.speed_kmh(1)),
                    "quarter_car_rigid_ring_wheel_hop_damping_ratio": 0.21}
    assert find([r], "quarter_car", ("bounce", "wheel hop"), "rigid_ring") is r
    assert find([r], "quarter_car", "bounce") is None


def test_resonances_answer_the_thesis_reference_rows():
    from nu_exudyn.report.reference import comparisons_for
    from nu_exudyn.studies.thesis_reference import load_reference
    rs = [Resonance("quarter_car", tm, mode, f, 0.3) for tm in ("single_point", "rigid_ring")
          for mode, f in (("bounce", 1.25), ("wheel hop", 11.0))]
    comps = comparisons_for(STUDIES["ch5-runout"], {"resonances": [r.as_dict() for r in rs]}, load_reference())
    by = {(c.ref_id, c.ours_label): c.ours for c in comps if c.ours is not None}
    assert by[("ch5_bounce_freq", "quarter car, single-point tyre")] == 1.25
    assert by[("ch5_wheel_hop_speed", "quarter car, rigid-ring tyre")] == pytest.approx(crossing_speed_kmh(11.0, 1, 0.3))


def test_points_go_out_most_expensive_first_and_come_back_in_grid_order():
    """RunContext.points with a cost: the executor sees the points longest first (so a study does not end
    on one long point with the other cores idle), the kind gets its rows in grid order."""
    from nu_exudyn.studies.kinds.base import RunContext
    handed = []

    def mapper(fn, grid, jobs=None, label="", progress=None):
        handed.extend(grid)
        return [fn(p) for p in grid]

    ctx = RunContext(quick=True, map_points=mapper)
    grid = [3.0, 40.0, 1.0, 40.0, 7.0]
    rows = ctx.points(lambda p: {"p": p}, grid, "t", cost=lambda p: p)
    assert handed == [40.0, 40.0, 7.0, 3.0, 1.0]
    assert [r["p"] for r in rows] == grid


def test_chapter5_cost_puts_the_ring_car_at_walking_speed_first():
    """The chapter-5 estimate orders the full car's points as their steps do: the ring never below the
    single point at the same speed (equal where its modes are not excited: the same step), walking speed
    above the wheel hop, every car point above the in-plane rigs' (the estimate is the rig's step rules,
    so it follows them)."""
    from nu_exudyn.params.tyre import load_tyre
    tyre = load_tyre(STUDIES["ch5-runout"].tyre)
    cost = lambda *p: chapter5_kind.point_cost(tyre, p)      # noqa: E731
    ring5, sp5 = cost("full_vehicle", "rigid_ring", "runout", None, 5.0), cost("full_vehicle", "single_point", "runout", None, 5.0)
    sp80 = cost("full_vehicle", "single_point", "runout", None, 80.0)
    fa = cost("fixed_axle", "rigid_ring", "runout", None, 5.0)
    assert ring5 >= sp5 > sp80 > 0 and sp5 > fa
