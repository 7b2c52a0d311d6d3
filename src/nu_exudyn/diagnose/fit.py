"""Fitting non-uniformities to measured order phasors through the linearised shared contact law.

Every response comes from :func:`nu_exudyn.models.linear.linearise_fixed_axle` (finite differences of
the one contact law) at the measured speeds, through :func:`nu_exudyn.models.linear.order_phasors` of a
unit effect; nothing here restates the tyre equations or names an effect. The baseline is runout at
every order (the thesis's assumption); the candidates are the effects that declare a fit basis
(models/effects), each a first-harmonic complex amplitude p (``Effect.from_fit``). Every model is
linear in the complex amplitudes, so each fit is one complex linear least-squares problem over the
training speeds.
"""
from dataclasses import dataclass
from itertools import combinations
import math

import numpy as np

from ..models.contact import ContactLaw
from ..models.effects import RadialRunout, fitted_effects
from ..models.effects.base import wrap_angle
from ..models.linear import linearise_fixed_axle, order_phasors
from ..models.nonuniformity import Nonuniformity

KMH = 1 / 3.6
RUNOUT = "runout"
_BY_NAME = {c.fit_basis.name: c for c in fitted_effects()}
EFFECTS = tuple(_BY_NAME)
PARAM_NAMES = {RUNOUT: ("rc_m", "rc_phase_rad"), **{n: c.fit_basis.keys for n, c in _BY_NAME.items()}}


@dataclass(frozen=True)
class Responses:
    """Complex [Fx, Fz] per unit complex amplitude at each speed: runout orders and the three effects."""

    speeds_kmh: np.ndarray
    orders: tuple
    runout: np.ndarray       # (speed, order, 2): per unit rc_n
    effects: dict            # name -> (speed, 2): first-harmonic response per unit parameter

    def columns(self, effects) -> np.ndarray:
        """First-harmonic design block (speed, 2, 1 + len(effects)): runout first, then the effects."""
        cols = [self.runout[:, 0, :]] + [self.effects[e] for e in effects]
        return np.stack(cols, axis=-1)


def responses(law: ContactLaw, Iw: float, speeds_kmh, orders) -> Responses:
    speeds_kmh = np.asarray(speeds_kmh, float)
    run = np.zeros((len(speeds_kmh), len(orders), 2), complex)
    eff = {e: np.zeros((len(speeds_kmh), 2), complex) for e in EFFECTS}
    for i, v in enumerate(speeds_kmh):
        lin = linearise_fixed_axle(law, v * KMH, Iw)
        for j, n in enumerate(orders):
            unit = [0j] * n
            unit[n - 1] = 1.0
            run[i, j] = order_phasors(lin, Nonuniformity.of(RadialRunout.of_orders(unit)), (n,))[0]
        for e, cls in _BY_NAME.items():
            eff[e][i] = order_phasors(lin, Nonuniformity.of(cls.from_fit(1.0 + 0j)), (1,))[0]
    return Responses(speeds_kmh=speeds_kmh, orders=tuple(orders), runout=run, effects=eff)


@dataclass(frozen=True)
class Model:
    """A non-uniformity as complex amplitudes: runout per order, plus any first-harmonic effects."""

    runout: tuple            # complex rc_n per order of Responses.orders
    effects: dict            # effect name -> complex amplitude

    def phasors(self, resp: Responses, idx=None) -> np.ndarray:
        """Model [Fx, Fz] order phasors (speed, order, 2) at the speeds idx (default all)."""
        idx = np.arange(len(resp.speeds_kmh)) if idx is None else np.asarray(idx)
        out = resp.runout[idx] * np.asarray(self.runout)[None, :, None]
        for e, p in self.effects.items():
            out[:, 0, :] += resp.effects[e][idx] * p
        return out

    def effect_force_N(self, resp: Responses, effect: str) -> float:
        """Largest first-harmonic force [N] the effect itself exerts at any measured speed, Fx or Fz."""
        return float(np.max(np.abs(resp.effects[effect] * self.effects[effect])))

    def params(self) -> dict:
        """The named parameters of the issue: amplitudes and phases in the package's conventions."""
        out = {}
        for j, rc in enumerate(self.runout):
            n = j + 1
            key, pkey = ("rc_m", "rc_phase_rad") if n == 1 else (f"rc_h{n}_m", f"rc_h{n}_phase_rad")
            out[key], out[pkey] = float(abs(rc)), wrap_angle(np.angle(rc))
        for e, p in self.effects.items():
            out.update(_BY_NAME[e].fit_values(complex(p)))
        return out

    def nonuniformity(self, label: str = "") -> Nonuniformity:
        """The same model for the nonlinear law and the Exudyn rig."""
        effects = [RadialRunout.of_orders(self.runout)]
        effects += [_BY_NAME[e].from_fit(complex(p)) for e, p in self.effects.items()]
        return Nonuniformity(tuple(effects), label)


def baseline_model(Fz: np.ndarray, CFz: float) -> Model:
    """The thesis's assumption (section 5.3): every harmonic of the lowest-speed Fz is runout, rc = Fz/CFz."""
    return Model(runout=tuple(complex(x) / CFz for x in Fz[0]), effects={})


def fit_first_harmonic(base: Model, resp: Responses, Fx: np.ndarray, Fz: np.ndarray,
                       effects: tuple, train) -> tuple:
    """Least squares of rc1 and the effects on the first-harmonic Fx and Fz at the training speeds.

    Higher orders keep the baseline's runout. Returns (model, training residual sum of squares [N^2],
    number of real data values).
    """
    train = np.asarray(train)
    G = resp.columns(effects)[train]                     # (speed, channel, parameter)
    y = np.stack([Fx[train, 0], Fz[train, 0]], axis=1)  # (speed, channel)
    A = G.reshape(-1, G.shape[-1])
    b = y.reshape(-1)
    p, *_ = np.linalg.lstsq(A, b, rcond=None)
    rss = float(np.sum(np.abs(A @ p - b) ** 2))
    model = Model(runout=(complex(p[0]),) + base.runout[1:], effects=dict(zip(effects, map(complex, p[1:]))))
    return model, rss, 2 * b.size


def bic(rss: float, n: int, k: int) -> float:
    """Bayesian information criterion for Gaussian residuals of unknown variance."""
    return n * math.log(max(rss, 1e-300) / n) + k * math.log(n)


def candidate_sets() -> list:
    """Every non-empty combination of the effects, smallest first."""
    return [c for r in range(1, len(EFFECTS) + 1) for c in combinations(EFFECTS, r)]


def match_low_speed_radial_force(model: Model, law_of, Fz_low: np.ndarray, speed_kmh: float,
                                 r_axle: float, CFz: float, n_iter: int = 3, n_phi: int = 360) -> Model:
    """Adjust the runout harmonics of order >= 2 so that the *nonlinear* law reproduces the measured
    low-speed Fz harmonics.

    The linear model has no product terms, so a stiffness variation CFza sin(phi + theta) times the
    first-harmonic runout leaves an order-2 Fz of CFza rc / 2 that the baseline booked as runout; the
    nonlinear re-simulation would count it twice. ``law_of(nonuniformity)`` builds the ContactLaw;
    Fz at a fixed axle depends on phi only, so one evaluation per iteration suffices.
    """
    phi = np.arange(n_phi) * 2 * np.pi / n_phi
    Om = speed_kmh * KMH / law_of(model.nonuniformity()).re0_m
    orders = np.arange(1, len(model.runout) + 1)
    for _ in range(n_iter):
        nu = model.nonuniformity()
        fz = law_of(nu).evaluate(phi, Om, speed_kmh * KMH, r_axle, 0.0)["Fz_N"] + nu.body_load(phi, Om)[1]
        c = np.fft.rfft(fz)[orders] / n_phi
        # 2 Re(c e^{i n phi}) = Im(2 i c e^{i n phi}): the phasor of order n is 2 i c
        miss = Fz_low - 2j * c
        rc = tuple(model.runout[:1]) + tuple(r + m / CFz for r, m in zip(model.runout[1:], miss[1:]))
        model = Model(runout=rc, effects=model.effects)
    return model
