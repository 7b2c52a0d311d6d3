"""Causes of order force variations at any speeds, in any combination, on the single point or the ring.

One model for every format that gives order harmonics (HSU tables, and the phasors of a time series):
the order-n [Fx, Fz] phasor at speed v is

    X(v, n) = sum_terms G_term(v, n; body) p_term,

* terms: runout of order n (``runout``) and every effect that declares a fit basis (models/effects):
  radial stiffness variation, effective-radius variation and tangential force variation at any order,
  the mass unbalance at order 1; ``p`` is the term's complex amplitude (``Effect.from_fit``),
* ``G`` the linearised single-point fixed-axle response of a unit term (models.linear.order_phasors
  of the one contact law), nothing restated here,
* on the rigid ring, ``G`` is instead the ring's own linearised fixed-axle response
  (models.linear_body: models.tyre_body.RigidRing on the spinning rim, the contact on the ring), its two
  mode frequencies fitted within :data:`RING_BOUNDS_HZ`: the loaded vertical mode sqrt((kz + Cz_res) / m)
  (it shapes RFV, and TFV through the effective radius) and the ring's twist against the rim
  sqrt(krot / Iyy) (it shapes TFV only: Fz does not depend on the twist to first order). The sidewall
  stiffnesses follow from the frequencies (:func:`ring_tyre`), the damping ratios stay the sheet's. The
  twist is fitted only when the file has TFV; without it, it is held at the sheet's value.

Ring bounds are a choice, not a cited source: 60-110 Hz for the vertical and 25-60 Hz for the rotational
in-plane mode bracket the passenger-car values the rigid-ring literature quotes (MF-Swift, ~80 and
~35-40 Hz) and the bias-ply sheet's own 80/35 Hz (rigs.fixed_axle.body_frequencies_fixed_rim_hz).

Fitting: with phases the model is linear in the complex amplitudes (frequencies fixed) and the ring
frequencies join as bounded nonlinear parameters; with amplitudes only |X| is fitted (nonlinear), and
the phase of each order's runout is the reference (a common phase per order is not observable).
Confidence: linearised least-squares covariance, scaled by the residual (s^2 = RSS / dof), 95 %
intervals with Student's t.
"""
from dataclasses import dataclass, field, fields, replace
import math

import numpy as np
from scipy.optimize import least_squares, minimize_scalar
from scipy.stats import t as student_t

from ..models.effects import RadialRunout, fitted_effects
from ..models.effects.base import wrap_angle
from ..models.linear import contact_inputs, linearise_fixed_axle, order_phasors, with_load_inputs
from ..models.linear_body import linearise_body_speeds
from ..models.nonuniformity import Nonuniformity
from ..models.tyre_body import RigidRing, residual_stiffness

KMH = 1 / 3.6
RUNOUT = "runout"
RING = "rigid_ring"
SINGLE_POINT = "single_point"
RING_BOUNDS_HZ = {"Fz": (60.0, 110.0), "Fx": (25.0, 60.0)}
DEFAULT_RING_ZETA = 0.05       # when the tyre set has no [rigid_ring] block (a choice)
RING_KEYS = {"Fz": "ring_vertical_hz", "Fx": "ring_rotational_hz"}
RING_KIND = {"Fz": "fz", "Fx": "fx"}
CHANNELS = ("Fx", "Fz")
CI_LEVEL = 0.95
RING_GRID = 11                 # grid points of the ring's frequency over its bounds
RING_XTOL_HZ = 0.02            # the bounded search's tolerance (well inside any interval a table gives)
_BY_NAME = {c.fit_basis.name: c for c in fitted_effects()}
EFFECTS = tuple(_BY_NAME)
CAUSES = (RUNOUT,) + EFFECTS


def cause_orders(cause: str, orders) -> tuple:
    """Orders at which a cause can act: any for runout and effects with an ``order`` field, else 1."""
    if cause == RUNOUT or "order" in {f.name for f in fields(_BY_NAME[cause])}:
        return tuple(orders)
    return tuple(n for n in orders if n == 1)


def unit_nonuniformity(cause: str, order: int, p: complex = 1.0 + 0j) -> Nonuniformity:
    if cause == RUNOUT:
        unit = [0j] * order
        unit[order - 1] = p
        return Nonuniformity.of(RadialRunout.of_orders(unit))
    e = _BY_NAME[cause].from_fit(complex(p))
    return Nonuniformity.of(replace(e, order=order) if order != 1 else e)


def fit_nonuniformity(terms, p, label: str = "") -> Nonuniformity:
    """The non-uniformity of fitted terms (cause, order) with complex amplitudes p, all together."""
    return Nonuniformity.of(*[e for t, pj in zip(terms, p) for e in unit_nonuniformity(*t, complex(pj)).effects],
                            label=label)


def amplitude_keys(cause: str, order: int) -> tuple:
    a, ph = ("rc_m", "rc_phase_rad") if cause == RUNOUT else _BY_NAME[cause].fit_basis.keys
    if order == 1:
        return a, ph
    stem, unit = a.rsplit("_", 1)
    return f"{stem}_h{order}_{unit}", ph.replace("_phase_rad", f"_h{order}_phase_rad")


def term_values(cause: str, order: int, p: complex) -> dict:
    """{amplitude key: |.|, phase key: rad} of a fitted complex amplitude, in the effect's conventions."""
    if cause == RUNOUT:
        vals = {"rc_m": abs(p), "rc_phase_rad": wrap_angle(math.atan2(p.imag, p.real))}
    else:
        vals = _BY_NAME[cause].fit_values(complex(p))
    a, ph = amplitude_keys(cause, order)
    (a0, v0), (p0, w0) = vals.items()
    return {a: float(v0), ph: float(w0)}


@dataclass(frozen=True)
class Observations:
    """Measured order harmonics: values[speed, order, channel] (channel Fx, Fz), complex with phases or
    the amplitude |X| in the real part without; ``present`` says which entries the file has."""

    speeds_kmh: np.ndarray
    orders: tuple
    values: np.ndarray
    present: np.ndarray
    phases: bool
    sigma: np.ndarray = None        # standard error per entry [N]; None: unit weights, scaled by the residual


@dataclass(frozen=True)
class Plant:
    """Unit responses of every term at the observed speeds and orders, and the tyre's ring data."""

    speeds_kmh: np.ndarray
    orders: tuple
    omega0: np.ndarray               # wheel spin rate per speed [rad/s]
    unit: dict                       # (cause, order) -> (speed, 2) complex [Fx, Fz]
    ring_zeta: dict                  # channel -> damping ratio
    ring_sheet_hz: dict              # channel -> the sheet's mode frequency (starting point), or None
    Fz_scale_N_per_m: float          # CFz: the force of 1 m of runout at low speed
    law: object = None               # the contact law and wheel inertia (for the ring's responses)
    Iw: float = None
    ring_cache: dict = field(default_factory=dict, compare=False, repr=False)


def ring_sheet(tyre) -> tuple:
    """({channel: sheet frequency [Hz]}, {channel: zeta}) of the loaded ring: vertical = sidewall and
    residual contact stiffness in parallel on the ring mass; rotational = the sidewall on the ring's
    spin inertia (the contact's tread slips, it adds damping rather than stiffness in rolling)."""
    r = tyre.rigid_ring
    if r is None:
        return {"Fz": None, "Fx": None}, {"Fz": DEFAULT_RING_ZETA, "Fx": DEFAULT_RING_ZETA}
    kz = r.sidewall_kz_N_per_m + residual_stiffness(tyre.CFz_N_per_m, r.sidewall_kz_N_per_m)
    fz = math.sqrt(kz / r.ring_mass_kg) / (2 * math.pi)
    fx = math.sqrt(r.sidewall_krot_Nm_per_rad / r.ring_Iyy_kgm2) / (2 * math.pi)
    zz = r.sidewall_cz_Ns_per_m / (2 * math.sqrt(kz * r.ring_mass_kg))
    zx = r.sidewall_crot_Nms_per_rad / (2 * math.sqrt(r.sidewall_krot_Nm_per_rad * r.ring_Iyy_kgm2))
    return {"Fz": fz, "Fx": fx}, {"Fz": zz, "Fx": zx}


def plant(law, Iw: float, speeds_kmh, orders, causes=CAUSES) -> Plant:
    speeds_kmh = np.asarray(speeds_kmh, float)
    unit = {(c, n): np.zeros((len(speeds_kmh), 2), complex) for c in causes for n in cause_orders(c, orders)}
    om = np.zeros(len(speeds_kmh))
    for i, v in enumerate(speeds_kmh):
        lin = linearise_fixed_axle(law, v * KMH, Iw)
        om[i] = lin.Omega0
        for (c, n), arr in unit.items():
            arr[i] = order_phasors(lin, unit_nonuniformity(c, n), (n,))[0]
    f, z = ring_sheet(law.tyre)
    return Plant(speeds_kmh, tuple(orders), om, unit, z, f, law.tyre.CFz_N_per_m, law, float(Iw))


def ring_bounds(pl: Plant, ch: str) -> tuple:
    """Bounds of a ring frequency [Hz]; the loaded vertical mode cannot be below sqrt(4 CFz / m) (the
    sidewall and the residual contact in series must give CFz)."""
    lo, hi = RING_BOUNDS_HZ[ch]
    if ch == "Fz" and pl.law is not None and pl.law.tyre.rigid_ring is not None:
        lo = max(lo, 1.0001 * math.sqrt(4 * pl.law.tyre.CFz_N_per_m / pl.law.tyre.rigid_ring.ring_mass_kg)
                 / (2 * math.pi))
    return lo, hi


def ring_tyre(tyre, f_hz: dict):
    """The tyre set with the ring's sidewalls set for the mode frequencies {"Fz": loaded vertical,
    "Fx": twist} [Hz], the damping ratios kept: kz is the stiffer root of kz^2 / (kz - CFz) = m w^2
    (sidewall and residual contact in parallel on the ring, in series for the static CFz)."""
    r = tyre.rigid_ring
    Kz = r.ring_mass_kg * (2 * math.pi * f_hz["Fz"]) ** 2
    kz = 0.5 * (Kz + math.sqrt(max(Kz * Kz - 4 * Kz * tyre.CFz_N_per_m, 0.0)))
    krot = r.ring_Iyy_kgm2 * (2 * math.pi * f_hz["Fx"]) ** 2
    ring = replace(r, sidewall_kz_N_per_m=kz, sidewall_krot_Nm_per_rad=krot,
                   sidewall_cz_Ns_per_m=r.sidewall_cz_Ns_per_m * math.sqrt(kz / r.sidewall_kz_N_per_m),
                   sidewall_crot_Nms_per_rad=r.sidewall_crot_Nms_per_rad * math.sqrt(krot / r.sidewall_krot_Nm_per_rad))
    return replace(tyre, rigid_ring=ring)


def body_units(pl: Plant, f_hz: dict | None) -> dict:
    """(cause, order) -> (speed, 2) complex unit responses on the body: the plant's own on the single
    point, the linearised ring's at the frequencies f_hz (cached on the plant)."""
    if f_hz is None:
        return pl.unit
    key = (round(float(f_hz["Fz"]), 9), round(float(f_hz["Fx"]), 9))
    if key not in pl.ring_cache:
        body = RigidRing(ring_tyre(pl.law.tyre, f_hz))
        lins = linearise_body_speeds(body, pl.speeds_kmh * KMH, pl.Iw)
        # every term's input phasor per speed: the contact part once, the body loads at each ring (they grow
        # with the spin rate, a tread force's moment with the ring centre's height, which the sidewall's
        # static deflection sets)
        if "contact_inputs" not in pl.ring_cache:
            pl.ring_cache["contact_inputs"] = {t: (nu, contact_inputs(nu)) for t in pl.unit
                                               for nu in (unit_nonuniformity(*t),)}
        r0 = lins[0].r0_m
        inputs = {t: np.array([with_load_inputs(w, nu, om, r0)[t[1]] for om in pl.omega0]) if nu.loads_body
                  else np.tile(w[t[1]], (len(pl.omega0), 1))
                  for t, (nu, w) in pl.ring_cache["contact_inputs"].items()}
        A = np.stack([lin.A for lin in lins])[:, None]                      # (speed, 1, m, m)
        om = np.outer(pl.omega0, pl.orders)[..., None, None]                # (speed, order, 1, 1)
        B = np.stack([lin.B for lin in lins])[:, None]
        X = np.linalg.solve(1j * om * np.eye(A.shape[-1]) - A, np.broadcast_to(B, om.shape[:2] + B.shape[2:]))
        H = np.stack([lin.C for lin in lins])[:, None] @ X + np.stack([lin.D for lin in lins])[:, None]
        pl.ring_cache[key] = {(c, n): np.einsum("sij,sj->si", H[:, pl.orders.index(n)], w)
                              for (c, n), w in inputs.items()}
    return pl.ring_cache[key]


def ring_fitted(obs: "Observations", pl: Plant) -> tuple:
    """Channels whose ring frequency the file can fit: the vertical always, the twist with TFV."""
    return ("Fz", "Fx") if obs.present[:, :, CHANNELS.index("Fx")].any() else ("Fz",)


def ring_start(pl: Plant) -> dict:
    """The sheet's ring frequencies, inside the bounds."""
    out = {}
    for ch in ("Fz", "Fx"):
        lo, hi = ring_bounds(pl, ch)
        f = pl.ring_sheet_hz.get(ch)
        out[ch] = 0.5 * (lo + hi) if f is None else min(max(f, lo), hi)
    return out


@dataclass
class Fit:
    """One fitted model: its terms, body, parameters with covariance, and the residual."""

    terms: tuple                     # (cause, order)
    body: str
    p: np.ndarray                    # complex amplitude per term
    ring_hz: dict                    # channel -> Hz (rigid ring) or None
    cov: np.ndarray                  # covariance of the real parameter vector (see ``layout``)
    layout: tuple                    # per real parameter: (kind, index) with kind re/im/fz/fx
    rss: float                       # weighted residual sum of squares
    n: int                           # real data values
    k: int                           # real parameters
    predicted: np.ndarray = None     # (speed, order, channel) complex
    at_bound: tuple = ()

    @property
    def dof(self) -> int:
        return self.n - self.k

    @property
    def bic(self) -> float:
        return self.n * math.log(max(self.rss, 1e-300) / self.n) + self.k * math.log(self.n)

    @property
    def name(self) -> str:
        causes = sorted({c for c, _ in self.terms if c != RUNOUT}, key=CAUSES.index)
        parts = causes + ([RING] if self.body == RING else [])
        return "+".join(parts) if parts else "none"

    def params(self) -> dict:
        out = {}
        for (c, n), p in zip(self.terms, self.p):
            out.update(term_values(c, n, complex(p)))
        if self.body == RING:
            out.update({key: float(self.ring_hz[ch]) for ch, key in RING_KEYS.items()})
        return out

    def intervals(self) -> dict:
        """{key: (low, high)} 95 % intervals of every parameter (amplitudes, phases, ring frequencies);
        a parameter the data does not determine gets (-inf, inf)."""
        q = student_t.ppf(0.5 + CI_LEVEL / 2, self.dof) if self.dof > 0 else math.inf
        out = {}
        idx = {lay: i for i, lay in enumerate(self.layout)}
        for j, ((c, n), p) in enumerate(zip(self.terms, self.p)):
            a_key, ph_key = amplitude_keys(c, n)
            vals = term_values(c, n, complex(p))
            ir, ii = idx.get(("re", j)), idx.get(("im", j))
            g_amp = np.zeros(len(self.layout))
            g_ph = np.zeros(len(self.layout))
            mag = max(abs(p), 1e-150)      # squared below: must not underflow to 0
            if ir is not None:
                g_amp[ir], g_ph[ir] = p.real / mag, -p.imag / mag ** 2
            if ii is not None:
                g_amp[ii], g_ph[ii] = p.imag / mag, p.real / mag ** 2
            sa = _sd(g_amp, self.cov)
            out[a_key] = (vals[a_key] - q * sa, vals[a_key] + q * sa)
            if ii is not None:
                sp = q * _sd(g_ph, self.cov)
                # a phase known no better than +-pi is not known at all
                out[ph_key] = (vals[ph_key] - sp, vals[ph_key] + sp) if sp < math.pi else (-math.inf, math.inf)
            else:
                out[ph_key] = ("reference", "reference")
        for ch, key in RING_KEYS.items():
            if self.body != RING:
                continue
            if (RING_KIND[ch], 0) in idx:
                s = _sd(np.eye(len(self.layout))[idx[(RING_KIND[ch], 0)]], self.cov)
                out[key] = (self.ring_hz[ch] - q * s, self.ring_hz[ch] + q * s)
            else:
                out[key] = ("held at the sheet", "held at the sheet")
        return {k: (_finite(lo), _finite(hi)) for k, (lo, hi) in out.items()}


def _finite(x):
    return x if isinstance(x, str) or math.isfinite(x) else (math.inf if x > 0 else -math.inf)


def _covariance(J, rss, dof, sc) -> np.ndarray:
    """Least-squares covariance of the scaled unknowns, scaled back; with no degree of freedom left every
    variance is unknown (inf), not 0 * inf = nan."""
    if dof <= 0:
        return np.full((len(sc), len(sc)), math.inf)
    return np.linalg.pinv(J.T @ J) * (rss / dof) * np.outer(sc, sc)


def _sd(g, cov) -> float:
    # an unidentifiable parameter has an infinite variance: inf - inf in the product would be nan
    used = np.flatnonzero(g)
    block = cov[np.ix_(used, used)]
    if not np.all(np.isfinite(block)):
        return math.inf
    v = float(g[used] @ block @ g[used])
    return math.sqrt(v) if v >= 0 and math.isfinite(v) else math.inf


def _design(pl: Plant, terms, ring_hz=None) -> np.ndarray:
    """(speed, order, channel, term) complex design array on the single point (ring_hz None) or the
    ring at the frequencies ring_hz."""
    unit = body_units(pl, ring_hz)
    A = np.zeros((len(pl.speeds_kmh), len(pl.orders), 2, len(terms)), complex)
    for j, (c, n) in enumerate(terms):
        A[:, pl.orders.index(n), :, j] = unit[(c, n)]
    return A


def _weights(obs: Observations) -> np.ndarray:
    return np.ones(obs.values.shape) if obs.sigma is None else 1.0 / np.asarray(obs.sigma, float)


def _layout(terms, obs: Observations, body: str) -> tuple:
    lay = []
    first = {}
    for j, (c, n) in enumerate(terms):
        lay.append(("re", j))
        # amplitudes only: the first term of each order carries the order's phase reference
        if obs.phases or first.setdefault(n, j) != j:
            lay.append(("im", j))
    return tuple(lay)


def _unpack(x, layout, n_terms, ring_hz=None):
    """Complex amplitudes and ring frequencies of a real parameter vector; frequencies the layout does
    not hold are ring_hz's (held)."""
    p = np.zeros(n_terms, complex)
    f = dict(ring_hz or {})
    for v, (kind, j) in zip(x, layout):
        if kind == "re":
            p[j] += v
        elif kind == "im":
            p[j] += 1j * v
        else:
            f["Fz" if kind == "fz" else "Fx"] = v
    return p, (f or None)


def fit(obs: Observations, pl: Plant, terms, body: str = SINGLE_POINT, start: "Fit | None" = None,
        n_starts: int = 3, seed: int = 0, ring_search: str = "auto") -> Fit:
    """Least squares of the terms (and, on the ring, its mode frequencies) to the observations.

    Each ring frequency is profiled in turn -- the amplitude fit on a grid over its bounds, then a
    bounded scalar search around the best grid point, the other frequency held; the vertical first, which
    RFV fixes whatever the twist (``ring_search`` "global"; "auto" is that unless ``start`` is a ring fit, then
    "local": one bounded search per frequency within a grid step of the start's; "held": the start's
    frequencies kept, for screening). The covariance with the amplitudes comes from the full Jacobian
    at the optimum."""
    terms = tuple(terms)
    if body != RING:
        return _fit_at(obs, pl, terms, None, start, n_starts, seed)
    free = ring_fitted(obs, pl)
    cur = ring_start(pl)
    best = None
    if ring_search == "auto":
        ring_search = "local" if start is not None and start.body == RING else "global"
    if ring_search != "global":
        cur = {**cur, **start.ring_hz}
        best = _fit_at(obs, pl, terms, cur, start, n_starts, seed)
        if ring_search == "held":
            return _with_frequency(obs, pl, best, free)

    def at(ch, f, prev, ns=0):
        return _fit_at(obs, pl, terms, {**cur, ch: float(f)}, prev, ns, seed)

    for sweep in ((0,) if ring_search == "global" else (1,)):
        for ch in free:
            lo, hi = ring_bounds(pl, ch)
            if sweep == 0:
                grid = np.linspace(lo, hi, RING_GRID)
                fits, prev = [], best or start
                for k, fr in enumerate(grid):
                    prev = at(ch, fr, prev, n_starts if (k == 0 and best is None) else 0)
                    fits.append(prev)
                i = int(np.argmin([f.rss for f in fits]))
                seed_fit, bracket = fits[i], (grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)])
            else:
                step = (hi - lo) / (RING_GRID - 1)
                seed_fit = best
                bracket = (max(lo, cur[ch] - step), min(hi, cur[ch] + step))
            res = minimize_scalar(lambda fr: at(ch, fr, seed_fit).rss, bounds=bracket, method="bounded",
                                  options={"xatol": RING_XTOL_HZ})
            cand = [seed_fit, at(ch, float(res.x), seed_fit)] + ([best] if best is not None else [])
            best = min(cand, key=lambda f: f.rss)
            cur = dict(best.ring_hz)
    return _with_frequency(obs, pl, best, free)


def _residual(obs: Observations, pl: Plant, terms, p, ring_hz) -> np.ndarray:
    m = (_design(pl, terms, ring_hz) @ p)[obs.present]
    y = obs.values[obs.present]
    w = _weights(obs)[obs.present]
    if obs.phases:
        d = (m - y) * w
        return np.concatenate([d.real, d.imag])
    return (np.abs(m) - y.real) * w


def _with_frequency(obs, pl, f: "Fit", free) -> "Fit":
    """The ring fit's covariance over amplitudes and the fitted frequencies (central differences, scaled)."""
    layout = f.layout + tuple((RING_KIND[ch], 0) for ch in free)
    nf = len(free)
    fr = [f.ring_hz[ch] for ch in free]
    sc = np.array([1.0 / max(float(np.max(np.abs(pl.unit[f.terms[j]]))), 1e-300) for _, j in f.layout] + fr)

    def r(xs):
        p, _ = _unpack(xs[:-nf] * sc[:-nf], f.layout, len(f.terms))
        return _residual(obs, pl, f.terms, p, {**f.ring_hz, **dict(zip(free, xs[-nf:] * sc[-nf:]))})

    x0 = np.array([_component(f.p, kind, j) for kind, j in f.layout] + fr) / sc
    J = np.zeros((f.n, len(x0)))
    for k in range(len(x0)):
        # the frequencies' step is larger: the ring's responses come from a finite-difference linearisation
        h = (1e-6 if k < len(x0) - nf else 1e-4) * max(abs(x0[k]), 1e-3)
        e = np.zeros(len(x0))
        e[k] = h
        J[:, k] = (r(x0 + e) - r(x0 - e)) / (2 * h)
    dof = f.n - len(layout)
    cov = _covariance(J, f.rss, dof, sc)
    at = []
    for i, ch in enumerate(free):
        lo, hi = ring_bounds(pl, ch)
        if not lo * (1 + 1e-3) < f.ring_hz[ch] < hi * (1 - 1e-3):
            at.append(len(f.layout) + i)
    return Fit(f.terms, RING, f.p, f.ring_hz, cov, layout, f.rss, f.n, len(layout), f.predicted, tuple(at))


def _component(p, kind, j) -> float:
    return p[j].real if kind == "re" else p[j].imag


def _fit_at(obs: Observations, pl: Plant, terms, ring_hz, start, n_starts, seed) -> Fit:
    """Amplitudes only (body fixed: single point, or the ring at the frequencies ring_hz {"Fz", "Fx"})."""
    layout = _layout(terms, obs, SINGLE_POINT)
    fdict = None if ring_hz is None else dict(ring_hz)
    w = _weights(obs)[obs.present]
    y = obs.values[obs.present]
    n = int(y.size * (2 if obs.phases else 1))
    A = _design(pl, terms, fdict)[obs.present]
    # work in scaled parameters (a unit of each gives ~1 N somewhere): metres and N/m side by side
    sc = np.array([1.0 / max(float(np.max(np.abs(pl.unit[terms[j]]))), 1e-300) for _, j in layout])
    D = np.zeros((len(layout), len(terms)), complex)      # p = (xs * sc) @ D
    for i, (kind, j) in enumerate(layout):
        D[i, j] = sc[i] * (1.0 if kind == "re" else 1j)
    AD = A @ D.T                                           # (values, real parameters) complex

    def resid(xs):
        m = AD @ xs
        if obs.phases:
            d = (m - y) * w
            return np.concatenate([d.real, d.imag])
        return (np.abs(m) - y.real) * w

    def jac(xs):
        if obs.phases:
            Aw = AD * w[:, None]
            return np.concatenate([Aw.real, Aw.imag])
        m = AD @ xs
        return np.real(np.conj(m)[:, None] * AD) / np.maximum(np.abs(m), 1e-300)[:, None] * w[:, None]

    best = None
    for x0 in _starts(obs, A, terms, layout, start, n_starts, seed):
        x0 = x0 / sc
        if obs.phases:               # linear: one solve is the answer
            xs = np.linalg.lstsq(jac(x0), -resid(np.zeros_like(x0)), rcond=None)[0]
            fun, J = resid(xs), jac(xs)
            cost = float(fun @ fun)
        else:
            # MINPACK's Levenberg-Marquardt (few Python calls) needs at least as many values as unknowns
            sol = least_squares(resid, x0, jac=jac, method="lm" if n >= len(x0) else "trf")
            xs, fun, J, cost = sol.x, sol.fun, sol.jac, float(sol.fun @ sol.fun)
        if best is None or cost < best[3]:
            best = (xs, fun, J, cost)
        if obs.phases:
            break
    xs, fun, J, rss = best
    dof = n - len(layout)
    cov = _covariance(J, rss, dof, sc)
    p = (xs * sc) @ np.where(D != 0, D / np.where(D != 0, sc[:, None], 1), 0)
    body = SINGLE_POINT if ring_hz is None else RING
    out = Fit(terms, body, p, fdict, cov, layout, rss, n, len(layout))
    out.predicted = _design(pl, terms, fdict) @ p
    return out


def _starts(obs, A, terms, layout, start, n_starts, seed):
    """Starting points (real, unscaled): the amplitude guess, a previous fit's values, and random
    relative phases (amplitudes only: |X| has local minima in them)."""
    rng = np.random.default_rng(seed)
    y = obs.values[obs.present]
    w = _weights(obs)[obs.present]
    guesses = []
    if start is not None:
        prev = dict(zip(start.terms, start.p))
        guesses.append(np.array([prev.get(t, 0j) for t in terms]))
    if obs.phases:
        guesses.append(np.zeros(len(terms), complex))
    elif n_starts or start is None:
        mag = np.abs(np.linalg.lstsq(np.abs(A) * w[:, None], y.real * w, rcond=None)[0])
        guesses.append(mag.astype(complex))
        guesses += [mag * np.exp(1j * rng.uniform(-np.pi, np.pi, len(terms))) for _ in range(n_starts)]
    out = []
    for g in guesses:
        out.append(np.array([g[j].real if kind == "re" else g[j].imag for kind, j in layout], float))
    return out


def rms_N(f: Fit, obs: Observations) -> float:
    """rms of the residual over the values the file has [N] (amplitudes or phasors, as the file gives)."""
    m = f.predicted[obs.present]
    y = obs.values[obs.present]
    d = np.abs(m - y) if obs.phases else np.abs(m) - y.real
    return float(math.sqrt(np.mean(d ** 2)))
