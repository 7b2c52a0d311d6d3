"""Wheel orders against modes: a non-uniformity of order n excites at n times the wheel's rotation
frequency, f = n V / (2 pi re), so its line meets a mode of frequency f_m at V = 2 pi f_m re / n.

The one place that formula lives; ``Resonance`` is the typed record a study's summary carries for a
mode (instead of key strings such as ``quarter_car_single_point_bounce_speed_kmh``).
"""
from dataclasses import asdict, dataclass
import math

KMH_PER_MPS = 3.6
ORDERS = (1, 2, 3, 4)


def order_frequency_hz(speed_kmh, order: int, re_m: float):
    """Frequency [Hz] of wheel order ``order`` at forward speed ``speed_kmh``: n V / (2 pi re)."""
    return order * (speed_kmh / KMH_PER_MPS) / (2 * math.pi * re_m)


def crossing_speed_kmh(freq_hz: float, order: int, re_m: float) -> float:
    """Speed [km/h] at which wheel order ``order`` meets a mode of frequency ``freq_hz``."""
    return 2 * math.pi * freq_hz * re_m / order * KMH_PER_MPS


@dataclass(frozen=True)
class Resonance:
    """One mode of one model: frequency [Hz], damping ratio [-] (nan where not computed) and the
    rolling radius re [m] that turns it into wheel-order crossing speeds."""
    model: str              # fixed_axle | quarter_car | full_vehicle
    tyre_model: str         # single_point | rigid_ring | point_spring (the full car's eigen-analysis)
    mode: str               # "bounce", "wheel hop", "body pitch", "ring rotation", ...
    freq_hz: float
    re_m: float
    damping_ratio: float = math.nan

    def speed_kmh(self, order: int = 1) -> float:
        return crossing_speed_kmh(self.freq_hz, order, self.re_m)

    @property
    def key(self) -> str:
        """A flat name for the scalar view of a summary (``model_tyre_model_mode``)."""
        return "_".join(p.replace(" ", "_") for p in (self.model, self.tyre_model, self.mode) if p)

    def as_dict(self) -> dict:
        return {**asdict(self), "order1_speed_kmh": self.speed_kmh(1)}

    @classmethod
    def from_dict(cls, d: dict) -> "Resonance":
        return cls(d["model"], d["tyre_model"], d["mode"], float(d["freq_hz"]), float(d["re_m"]),
                   float(d.get("damping_ratio", math.nan)))


def resonance_scalars(resonances) -> dict:
    """The flat scalar view of typed records (frequency, order-1 speed, damping): derived, never parsed."""
    out = {}
    for r in resonances:
        out[f"{r.key}_hz"] = float(r.freq_hz)
        out[f"{r.key}_order1_speed_kmh"] = float(r.speed_kmh(1))
        if math.isfinite(r.damping_ratio):
            out[f"{r.key}_damping_ratio"] = float(r.damping_ratio)
    return out


def find(resonances, model: str, mode, tyre_model: str | None = None):
    """The first record of ``model`` whose mode is ``mode`` (or one of a tuple of names), optionally of
    one tyre body; None if there is none."""
    names = (mode,) if isinstance(mode, str) else tuple(mode)
    for r in resonances:
        if r.model == model and r.mode in names and (tyre_model is None or r.tyre_model == tyre_model):
            return r
    return None
