"""Kind ``chapter5``: one non-uniformity on the fixed axle, the quarter car and the full car over speed
(thesis chapter 5, Figs. 5.4-5.14)."""
from dataclasses import replace
from functools import partial

import pandas as pd

from ...models.contact import ContactLaw
from ..resonances import quarter_car_resonances, summary_of
from .base import KMH, StudyKind, grid_range


FV_SPEEDS = grid_range(5.0, 150.0, 5.0)      # issue 6: 0-150 km/h at 5 km/h (a car at 0 km/h does not roll)
# the nonlinear car's own speeds (its points are the report's cost): the twin carries the 5 km/h grid,
# the nonlinear car runs 5 km/h apart where the car resonates on the Campbell diagram -- body modes
# (order 1 at 8-13 km/h), the wheel hop at orders 4..2 (20-40 km/h) and 1 (~78 km/h) -- and every
# 10-30 km/h between, so that each resonance has its own points and neighbours on both sides (the
# conclusions' peak-over-trough windows) and the twin is checked over the whole range
FV_NONLINEAR_SPEEDS = (5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 40.0, 50.0, 60.0, 70.0, 75.0, 80.0, 85.0, 90.0,
                       100.0, 120.0, 150.0)
FV_QUICK = (80.0,)                      # the wheel-hop speed: one full-car point per curve in quick runs
POINT_COLUMNS = ("model", "tyre_model", "nonuniformity", "phase_rad", "speed_kmh")


def chapter5_point(tyre, point):
    """One chapter-5 operating point; lift-off is recorded as a skipped point with its reason."""
    from ...models.catalogue import named_nonuniformity
    from ...rigs.fixed_axle import steady_state, make_rig
    from ...rigs.quarter_car import QuarterCarRig
    model, tyre_model, name, phase, speed_kmh = point
    nonuni = named_nonuniformity(name, tyre, phase)
    V = speed_kmh * KMH
    if model == "full_vehicle":
        out = full_vehicle_point(tyre, tyre_model, nonuni, speed_kmh)
    else:
        if model == "fixed_axle":
            rig = make_rig(ContactLaw(tyre, nonuni), tyre.Iw_nonuniformity_kgm2, V, tyre_model)
        elif model == "quarter_car":
            rig = QuarterCarRig(tyre, nonuni, V, tyre_model)
        else:
            raise ValueError(f"unknown vehicle model {model!r}")
        out = steady_state(rig)
    out["Fx_amp_N"] = out["Fx_pp_N"] / 2
    out["Fz_amp_N"] = out["Fz_pp_N"] / 2
    if "az_body_pp_mps2" in out:
        out["az_body_amp_mps2"] = out["az_body_pp_mps2"] / 2
    if out["lift_off"]:
        out.update(status="skipped", error=f"tyre lift-off (min contact Fz {out['contact_Fz_min_N']:.0f} N)")
    return out


#: CPU estimate [s] of a fixed-axle or quarter-car point (for the order of the points only)
IN_PLANE_POINT_COST_S = 0.5


def point_cost(tyre, point) -> float:
    """Estimated CPU seconds of a chapter-5 point, so that the study hands out the full car's slow points
    (walking speed, the rigid ring: up to a minute) first and ends on the in-plane rigs' short ones."""
    from ...rigs.full_vehicle import point_cost_s
    model, tyre_model, _, _, speed_kmh = point
    return point_cost_s(tyre, tyre_model, speed_kmh) if model == "full_vehicle" else IN_PLANE_POINT_COST_S


def full_vehicle_point(tyre, tyre_model, nonuni, speed_kmh):
    """Straight running of the full car; its status (failed above the car's periodicity tolerance)
    comes with its scalars from the one rule of rigs/steady.point_status, as every rig's."""
    from ...rigs.full_vehicle import straight_run
    return straight_run(tyre, nonuni, speed_kmh, tyre_model=tyre_model)


def full_vehicle_twin_rows(tyre, study, quick) -> pd.DataFrame:
    """The full car's frequency-domain twin beside its ``full_vehicle`` rows: the same speed grid, tyre
    body and non-uniformities, computed once per study (well under a second a speed, no time stepping).
    A speed whose linear contact-force amplitude exceeds the static load is flagged ``lift_off`` (the
    linear twin stops describing the car there); it stays ``ok``, as the linear result it is."""
    from ...errors import InputError
    from ...models.catalogue import named_nonuniformity
    from ...rigs.full_vehicle_twin import MODEL, car_order_response
    speeds = list(FV_QUICK if quick else FV_SPEEDS)
    parts = []
    for name in study.nonuniformity_names:
        for ph in study.phases_rad:
            try:
                df = car_order_response(tyre, named_nonuniformity(name, tyre, ph), speeds)
                df["status"], df["error"] = "ok", ""
            except InputError:
                raise
            except Exception as exc:      # the twin's failure is its rows', not the study's
                df = pd.DataFrame({"speed_kmh": speeds, "status": "failed", "lift_off": False,
                                   "error": f"{type(exc).__name__}: {exc}"[:300]})
            df["nonuniformity"], df["phase_rad"] = name, ph
            parts.append(df)
    out = pd.concat(parts, ignore_index=True)
    out["model"], out["tyre_model"] = MODEL, "single_point"
    out["twin_note"] = ["linear contact force amplitude exceeds the static load (lift-off)" if lo else ""
                        for lo in out["lift_off"]]
    return out


MODEL_FILES_KNOWN = ("fixed_axle", "quarter_car", "full_vehicle")   # the models Study.parameter_files knows
COMPARE_KMH = 80.0       # the wheel-hop speed, on every grid (quick included)


def tyre_bodies_on_cars(study, df) -> dict:
    """Each tyre body's Fz amplitude at COMPARE_KMH on the quarter car and on the full car, and their
    ratio (issue 15: the ring on the car), for the study's first non-uniformity and phase."""
    if not {"model", "tyre_model", "Fz_amp_N"} <= set(df.columns):
        return {}
    ph = study.phases_rad[0]
    at = df[(df["status"] == "ok") & (df["speed_kmh"] == COMPARE_KMH)
            & (df["nonuniformity"] == study.nonuniformity_names[0])
            & (df["phase_rad"].fillna(-1.0) == (-1.0 if ph is None else ph))]
    out = {}
    for tm in study.tyre_models:
        amp = {}
        for model in ("quarter_car", "full_vehicle"):
            sub = at[(at["model"] == model) & (at["tyre_model"] == tm)]
            if len(sub):
                amp[model] = out[f"Fz_amp_N_at_{COMPARE_KMH:g}kmh_{model}_{tm}"] = float(sub["Fz_amp_N"].iloc[0])
        if len(amp) == 2 and amp["quarter_car"] > 0:
            out[f"Fz_amp_full_over_quarter_at_{COMPARE_KMH:g}kmh_{tm}"] = amp["full_vehicle"] / amp["quarter_car"]
    return out


class Chapter5(StudyKind):
    name = "chapter5"
    report_part = "chapter-5"
    figure = "chapter5"

    def part(self, study):
        # a study over several stiffness-variation phases is the thesis's section 5.5
        return "phase" if len(study.phases_rad) > 1 else self.report_part

    def grid(self, study, quick):
        speeds = super().grid(study, quick)
        # the full car (every tyre body on the front-left wheel) has its own speed grid
        fv = list(FV_QUICK if quick else FV_NONLINEAR_SPEEDS)
        return [(model, tm, name, ph, v) for model in study.models for tm in study.tyre_models
                for name in study.nonuniformity_names for ph in study.phases_rad
                for v in (fv if model == "full_vehicle" else speeds)]

    def point_files(self, study, point, tyre=None):
        # one vehicle model and one non-uniformity: its profile file, not the other entries' (the
        # catalogue entry itself is in point_identity), not the other models' vehicle data
        from ...params.nonuniformity_data import catalogue_dir
        model, tyre_model, name = point[:3]
        if model not in MODEL_FILES_KNOWN:
            return super().point_files(study, point, tyre)      # a model this rule does not know: all files
        one = replace(study, models=(model,), tyre_models=(tyre_model,), nonuniformity_names=(name,))
        table = catalogue_dir() / "catalogue.toml"
        return [f for f in one.parameter_files(tyre) if f != table]

    def point_identity(self, study, point, quick):
        # the point tuple names model, tyre body, non-uniformity, phase and speed: nothing else of the
        # study matters, so the studies share their points
        from ...params.nonuniformity_data import catalogue
        cat = catalogue()
        return {"catalogue": {p.strip(): cat.get(p.strip()) for p in point[2].split("+")}, "quick": quick}

    def run(self, study, params, ctx):
        grid = self.grid(study, ctx.quick)
        df = pd.DataFrame(ctx.points(partial(chapter5_point, params), grid, study.name,
                                     cost=partial(point_cost, params)))
        for i, col in reversed(list(enumerate(POINT_COLUMNS))):
            df.insert(0, col, [p[i] for p in grid])
        if "full_vehicle" in study.models:
            twin = full_vehicle_twin_rows(params, study, ctx.quick)
            df = pd.concat([df, twin[[c for c in df.columns if c in twin.columns]
                                     + [c for c in twin.columns if c not in df.columns]]], ignore_index=True)
        df["phase_rad"] = df["phase_rad"].astype(float)
        return df

    def summary(self, study, df, params):
        out = self._summary(study, df, params)
        out.update(tyre_bodies_on_cars(study, df))
        return out

    def _summary(self, study, df, params):
        records = quarter_car_resonances(params, study.tyre_models)
        if "full_vehicle" in study.models:
            from ...rigs.full_vehicle import full_vehicle_resonances
            records += full_vehicle_resonances(params.name)
        out = summary_of(records)
        if any("stiffness" in n for n in study.nonuniformity_names):
            out["cfza_for_180N_N_per_m"] = 180.0 / params.rho0_m
            out["cfza_note"] = ("CFza = 180 N / rho0 with rho0 = Fz0/CFz = %.1f mm; the thesis's 10721 N/m "
                                "implies rho0 = %.1f mm (180/10721), a loaded radius of %.4f m, which is "
                                "neither rf0 - Fz0/CFz (%.4f m) nor Table C.3's r0 = %.4f m"
                                % (params.rho0_m * 1e3, 180 / 10721 * 1e3, params.rf0_m - 180 / 10721,
                                   params.axle_height_m, params.r0_m))
        return out
