"""The modes a study's summary reports, as typed :class:`~nu_exudyn.analysis.wheel_orders.Resonance`
records: the quarter car's bounce and wheel hop, the rigid ring's modes on a fixed rim."""
from ..analysis.wheel_orders import Resonance
from ..params.tyre import TyreParams

#: the quarter car's named modes: the dominant coordinate of each
QUARTER_CAR_MODES = {"bounce": "body_z", "wheel hop": "hub_z"}
RING_MODES = ("ring rotation", "ring translation 1", "ring translation 2")


def quarter_car_resonances(params: TyreParams, tyre_models) -> list[Resonance]:
    """Bounce and wheel-hop modes of the quarter car (Exudyn eigen-analysis), one pair per tyre body."""
    from ..rigs.quarter_car import QuarterCarRig
    out = []
    for tm in tyre_models:
        rig = QuarterCarRig(params, None, 10.0, tm)
        modes = rig.eigenmodes()
        re = rig.V / rig.Omega0
        for mode, dominant in QUARTER_CAR_MODES.items():
            m = next(m for m in modes if m["dominant"] == dominant)
            out.append(Resonance("quarter_car", tm, mode, float(m["freq_hz"]), re, float(m["damping_ratio"])))
    return out


def ring_resonances(params: TyreParams, Iw: float) -> list[Resonance]:
    """The rigid ring's in-plane modes on a fixed rim (Exudyn eigen-analysis)."""
    from ..models.contact import ContactLaw
    from ..rigs.fixed_axle import make_rig
    rig = make_rig(ContactLaw(params), Iw, 10.0, "rigid_ring")
    return [Resonance("fixed_axle", "rigid_ring", name, float(f), rig.law.re0_m)
            for name, f in zip(RING_MODES, rig.body_frequencies_fixed_rim_hz())]


def summary_of(resonances) -> dict:
    """A summary's part for typed records: the records (JSON-safe) and their flat scalar view."""
    from ..analysis.wheel_orders import resonance_scalars
    return {"resonances": [r.as_dict() for r in resonances], **resonance_scalars(resonances)}
