"""Driver inputs as data: time functions for steering-wheel angle, drive torque and brake torque.

Every signal is a frozen, hashable dataclass (a study can hash it into its cache key) with a fast
scalar ``sig(t) -> float`` for user functions and a vectorised ``sig.sample(t_array) -> ndarray``.
Signals are unit-free numbers; the channel they drive fixes the unit (SI: rad, N m). ``a + b`` is a
:class:`Sum`.

Before its start time a signal is 0 (its ``offset`` if it has one): a manoeuvre starts from straight
running and the input is added on top.
"""
import bisect
import csv
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..params._toml import take_number


class Signal:
    """Mixin: ``+`` builds a :class:`Sum`; subclasses give ``__call__`` and ``sample``."""

    def __add__(self, other):
        if not isinstance(other, Signal):
            return NotImplemented
        left = self.terms if isinstance(self, Sum) else (self,)
        right = other.terms if isinstance(other, Sum) else (other,)
        return Sum(left + right)


def _check_finite(owner, **values):
    for name, v in values.items():
        if v is not None:
            take_number(owner, name, v)


def _check_non_negative(owner, **values):
    for name, v in values.items():
        if v < 0.0:
            raise InputError(owner, name, f"must be >= 0, got {v!r}")


@dataclass(frozen=True)
class Constant(Signal):
    value: float = 0.0

    def __post_init__(self):
        _check_finite("Constant", value=self.value)

    def __call__(self, t: float) -> float:
        return float(self.value)

    def sample(self, t) -> np.ndarray:
        return np.full(np.shape(t), float(self.value))


@dataclass(frozen=True)
class Step(Signal):
    """``offset`` until ``t_start_s``, then a linear ramp over ``ramp_time_s`` to ``offset + amplitude``.

    ``ramp_time_s = 0`` is an ideal step (value ``offset + amplitude`` from ``t_start_s`` on).
    """

    amplitude: float
    t_start_s: float = 0.0
    ramp_time_s: float = 0.0
    offset: float = 0.0

    def __post_init__(self):
        _check_finite("Step", amplitude=self.amplitude, t_start_s=self.t_start_s,
                      ramp_time_s=self.ramp_time_s, offset=self.offset)
        _check_non_negative("Step", ramp_time_s=self.ramp_time_s)

    def __call__(self, t: float) -> float:
        if t < self.t_start_s:
            return float(self.offset)
        if self.ramp_time_s == 0.0 or t >= self.t_start_s + self.ramp_time_s:
            return float(self.offset + self.amplitude)
        return self.offset + self.amplitude * (t - self.t_start_s) / self.ramp_time_s

    def sample(self, t) -> np.ndarray:
        t = np.asarray(t, float)
        if self.ramp_time_s == 0.0:
            return np.where(t >= self.t_start_s, self.offset + self.amplitude, self.offset)
        frac = np.clip((t - self.t_start_s) / self.ramp_time_s, 0.0, 1.0)
        return self.offset + self.amplitude * frac


@dataclass(frozen=True)
class Ramp(Signal):
    """``offset`` until ``t_start_s``, then rising at ``rate_per_s`` for ``duration_s`` (None: for ever)."""

    rate_per_s: float
    t_start_s: float = 0.0
    duration_s: float | None = None
    offset: float = 0.0

    def __post_init__(self):
        _check_finite("Ramp", rate_per_s=self.rate_per_s, t_start_s=self.t_start_s,
                      duration_s=self.duration_s, offset=self.offset)
        if self.duration_s is not None:
            _check_non_negative("Ramp", duration_s=self.duration_s)

    def _elapsed_max(self):
        return math.inf if self.duration_s is None else self.duration_s

    def __call__(self, t: float) -> float:
        dt = min(max(t - self.t_start_s, 0.0), self._elapsed_max())
        return self.offset + self.rate_per_s * dt

    def sample(self, t) -> np.ndarray:
        dt = np.clip(np.asarray(t, float) - self.t_start_s, 0.0, self._elapsed_max())
        return self.offset + self.rate_per_s * dt


@dataclass(frozen=True)
class Sine(Signal):
    """``amplitude sin(2 pi f (t - t_start) + phase)`` from ``t_start_s``, for ``periods`` periods
    (None: continuing). ``periods=1, phase_rad=0`` is the single-period sine of ISO 7401 section 11 and
    of a lane change; the signal is 0 (``offset``) outside its window."""

    amplitude: float
    frequency_hz: float
    t_start_s: float = 0.0
    periods: float | None = None
    phase_rad: float = 0.0
    offset: float = 0.0

    def __post_init__(self):
        _check_finite("Sine", amplitude=self.amplitude, frequency_hz=self.frequency_hz,
                      t_start_s=self.t_start_s, periods=self.periods, phase_rad=self.phase_rad,
                      offset=self.offset)
        if self.frequency_hz <= 0.0:
            raise InputError("Sine", "frequency_hz", f"must be > 0, got {self.frequency_hz!r}")
        if self.periods is not None and self.periods <= 0.0:
            raise InputError("Sine", "periods", f"must be > 0, got {self.periods!r}")

    def _t_end(self):
        return math.inf if self.periods is None else self.t_start_s + self.periods / self.frequency_hz

    def __call__(self, t: float) -> float:
        if t < self.t_start_s or t > self._t_end():
            return float(self.offset)
        arg = 2.0 * math.pi * self.frequency_hz * (t - self.t_start_s) + self.phase_rad
        return self.offset + self.amplitude * math.sin(arg)

    def sample(self, t) -> np.ndarray:
        t = np.asarray(t, float)
        arg = 2.0 * np.pi * self.frequency_hz * (t - self.t_start_s) + self.phase_rad
        inside = (t >= self.t_start_s) & (t <= self._t_end())
        return self.offset + np.where(inside, self.amplitude * np.sin(arg), 0.0)


def _interp_scalar(ts, vs, t):
    """Linear interpolation on sorted tuples, holding the end values outside."""
    if t <= ts[0]:
        return vs[0]
    if t >= ts[-1]:
        return vs[-1]
    i = bisect.bisect_right(ts, t)
    t0, t1 = ts[i - 1], ts[i]
    return vs[i - 1] + (vs[i] - vs[i - 1]) * (t - t0) / (t1 - t0)


@dataclass(frozen=True)
class BandLimitedRandom(Signal):
    """Seeded random input with a flat amplitude spectrum over ``[f_low_hz, f_high_hz]``.

    A periodic multisine of period ``period_s`` (default: ``duration_s``, one period): every frequency
    k / period_s inside the band has the same amplitude and a random phase drawn from
    ``numpy.random.default_rng(seed)``; nothing outside the band. A flat, leakage-free spectrum is what
    an H1 estimate over the band needs (ISO 7401 section 12; ISO/TR 8726). It is scaled so that its rms
    (over a period) is ``rms`` or its largest |value| is ``peak`` (exactly one of the two), and repeats
    from ``t_start_s`` for ``duration_s``; ``fade_s`` is a raised-cosine fade in, ``fade_out_s``
    (default ``fade_s``) one out, so that the input starts (and ends) at zero like a driver's.

    A period shorter than the duration is for periodic analysis: once the response to the fade-in has
    died out the response is periodic too, and a DFT over one whole period (a boxcar window, no
    overlap, :func:`nu_exudyn.analysis.handling.h1_frf`) sees every excited line exactly, with no
    leakage; :meth:`steady_window_s` gives the last whole periods of the input.

    One period is tabulated once on a grid of ``points_per_period`` points per period of ``f_high_hz``
    (default 50) and interpolated linearly between; that costs < 0.2 % at the band edge.
    """

    f_low_hz: float
    f_high_hz: float
    duration_s: float
    seed: int
    rms: float | None = None
    peak: float | None = None
    t_start_s: float = 0.0
    fade_s: float = 0.0
    points_per_period: int = 50
    period_s: float | None = None
    fade_out_s: float | None = None
    _table: tuple = field(init=False, compare=False, hash=False, repr=False)

    def __post_init__(self):
        own = "BandLimitedRandom"
        _check_finite(own, f_low_hz=self.f_low_hz, f_high_hz=self.f_high_hz, duration_s=self.duration_s,
                      rms=self.rms, peak=self.peak, t_start_s=self.t_start_s, fade_s=self.fade_s,
                      period_s=self.period_s, fade_out_s=self.fade_out_s)
        if isinstance(self.seed, bool) or not isinstance(self.seed, int):
            raise InputError(own, "seed", f"must be an integer, got {self.seed!r}")
        if not 0.0 <= self.f_low_hz < self.f_high_hz:
            raise InputError(own, "f_low_hz", f"need 0 <= f_low_hz < f_high_hz, got "
                             f"{self.f_low_hz!r}, {self.f_high_hz!r}")
        if self.duration_s <= 0.0:
            raise InputError(own, "duration_s", f"must be > 0, got {self.duration_s!r}")
        if self.period_s is not None and not 0.0 < self.period_s <= self.duration_s:
            raise InputError(own, "period_s", f"must be in (0, duration_s], got {self.period_s!r}")
        if (self.rms is None) == (self.peak is None):
            raise InputError(own, "rms", "give exactly one of rms and peak")
        level = self.rms if self.rms is not None else self.peak
        if level <= 0.0:
            raise InputError(own, "rms" if self.rms is not None else "peak", f"must be > 0, got {level!r}")
        if self.fade_out_s is not None and not 0.0 <= self.fade_out_s <= self.duration_s:
            raise InputError(own, "fade_out_s", f"must be in [0, duration_s], got {self.fade_out_s!r}")
        if not 0.0 <= self.fade_s <= self.duration_s - self._fade_out():
            raise InputError(own, "fade_s", f"fade in and out must fit in duration_s, got {self.fade_s!r}")
        if isinstance(self.points_per_period, bool) or not isinstance(self.points_per_period, int) \
                or self.points_per_period < 4:
            raise InputError(own, "points_per_period", f"must be an integer >= 4, got {self.points_per_period!r}")
        period = self.period()
        k = np.round(self.frequencies_hz() * period).astype(int)
        if k.size == 0:
            raise InputError(own, "period_s" if self.period_s is not None else "duration_s",
                             "no frequency k/period falls inside the band; lengthen the period or widen the band")
        rng = np.random.default_rng(self.seed)
        phases = rng.uniform(0.0, 2.0 * np.pi, k.size)
        n = max(int(math.ceil(self.points_per_period * self.f_high_hz * period)), 4 * int(k[-1]))
        spec = np.zeros(n // 2 + 1, complex)
        spec[k] = np.exp(1j * phases)
        x = np.fft.irfft(spec, n) * n
        x = np.append(x, x[0])  # close the period so interpolation runs to its end
        x *= (self.rms / np.sqrt(np.mean(x[:-1] ** 2))) if self.rms is not None else self.peak / np.max(np.abs(x))
        tau = np.linspace(0.0, period, n + 1)
        object.__setattr__(self, "_table", (tuple(tau.tolist()), tuple(x.tolist())))

    def period(self) -> float:
        """The multisine's period [s] (``period_s``, or ``duration_s`` when that is not given)."""
        return self.duration_s if self.period_s is None else self.period_s

    def _fade_out(self):
        return self.fade_s if self.fade_out_s is None else self.fade_out_s

    def frequencies_hz(self) -> np.ndarray:
        """The excited frequencies (multiples of 1 / period inside the band)."""
        period = self.period()
        k = np.arange(1, int(math.floor(self.f_high_hz * period + 1e-9)) + 1)
        return k[k >= self.f_low_hz * period - 1e-9] / period

    def steady_window_s(self, periods: int) -> tuple:
        """``(t_from, t_to)``: the last ``periods`` whole periods of the input before its fade-out, where
        the response is periodic if the fade-in's transient has died out before ``t_from``."""
        if isinstance(periods, bool) or not isinstance(periods, int) or periods < 1:
            raise InputError("BandLimitedRandom", "periods", f"must be an integer >= 1, got {periods!r}")
        t_to = self.t_start_s + self.duration_s - self._fade_out()
        t_from = t_to - periods * self.period()
        if t_from < self.t_start_s + self.fade_s - 1e-9:
            raise InputError("BandLimitedRandom", "periods", f"{periods} periods of {self.period():g} s do not fit "
                             f"between the fade-in and the fade-out of the {self.duration_s:g} s input")
        return t_from, t_to

    def _envelope(self, tau):
        return _fade(tau, self.duration_s, self.fade_s, self._fade_out())

    def __call__(self, t: float) -> float:
        tau = t - self.t_start_s
        if tau < 0.0 or tau > self.duration_s:
            return 0.0
        ts, xs = self._table
        x = _interp_scalar(ts, xs, math.fmod(tau, ts[-1]))
        if tau < self.fade_s or tau > self.duration_s - self._fade_out():
            x *= float(self._envelope(np.array([tau]))[0])
        return x

    def sample(self, t) -> np.ndarray:
        ts, xs = self._table
        tau = np.asarray(t, float) - self.t_start_s
        x = np.interp(np.mod(tau, ts[-1]), ts, xs) * self._envelope(tau)
        return np.where((tau >= 0.0) & (tau <= self.duration_s), x, 0.0)


def _fade(tau, duration, fade_in, fade_out):
    w = np.ones(np.shape(tau))
    if fade_in > 0.0:
        w = np.minimum(w, 0.5 - 0.5 * np.cos(np.pi * np.clip(tau / fade_in, 0.0, 1.0)))
    if fade_out > 0.0:
        w = np.minimum(w, 0.5 - 0.5 * np.cos(np.pi * np.clip((duration - tau) / fade_out, 0.0, 1.0)))
    return w


@dataclass(frozen=True)
class Tabulated(Signal):
    """Linear interpolation in (time, value) pairs, holding the first and last value outside.

    ``times_s`` must increase strictly; build one from a file with :meth:`from_csv`.
    """

    times_s: tuple
    values: tuple
    source: str = "table"

    def __post_init__(self):
        object.__setattr__(self, "times_s", tuple(float(v) for v in self.times_s))
        object.__setattr__(self, "values", tuple(float(v) for v in self.values))
        if len(self.times_s) != len(self.values):
            raise InputError(self.source, "values", f"{len(self.values)} values for {len(self.times_s)} times")
        if len(self.times_s) < 2:
            raise InputError(self.source, "times_s", "need at least two rows")
        for i, (t, v) in enumerate(zip(self.times_s, self.values)):
            if not math.isfinite(t):
                raise InputError(self.source, f"times_s[{i}]", f"not a finite number ({t!r})")
            if not math.isfinite(v):
                raise InputError(self.source, f"values[{i}]", f"not a finite number ({v!r})")
            if i and t <= self.times_s[i - 1]:
                raise InputError(self.source, f"times_s[{i}]", f"time must increase strictly "
                                 f"({t!r} after {self.times_s[i - 1]!r})")

    @classmethod
    def from_csv(cls, path, column=None, time_column="time_s", scale=1.0):
        """Read ``time_column`` and ``column`` (default: the first other column) of a CSV with a header.

        Every problem is an :class:`InputError` naming the file and ``row N`` (the file's line number)
        and the column: a missing column, a non-number or NaN/inf, time not strictly increasing, fewer
        than two rows. ``scale`` converts the file's unit to SI (e.g. pi/180 for degrees).
        """
        path = Path(path)
        try:
            with open(path, newline="") as fh:
                rows = list(csv.reader(fh))
        except FileNotFoundError:
            raise InputError(path, None, "file not found") from None
        except (OSError, UnicodeDecodeError, csv.Error) as exc:
            raise InputError(path, None, f"cannot read ({exc})") from None
        if not rows:
            raise InputError(path, None, "empty file; expected a header row")
        header = [h.strip() for h in rows[0]]
        if time_column not in header:
            raise InputError(path, time_column, f"missing column (header: {','.join(header)})")
        if column is None:
            others = [h for h in header if h != time_column]
            if not others:
                raise InputError(path, "value", f"missing column (header: {','.join(header)})")
            column = others[0]
        if column not in header:
            raise InputError(path, column, f"missing column (header: {','.join(header)})")
        it, iv = header.index(time_column), header.index(column)
        times, values = [], []
        last = -math.inf
        for line_no, row in enumerate(rows[1:], start=2):
            if not row or all(not c.strip() for c in row):
                continue
            t = _cell(path, line_no, time_column, row, it)
            v = _cell(path, line_no, column, row, iv)
            if t <= last:
                raise InputError(path, f"row {line_no}, {time_column}",
                                 f"time must increase strictly ({t!r} after {last!r})")
            last = t
            times.append(t)
            values.append(v * scale)
        if len(times) < 2:
            raise InputError(path, column, f"need at least two data rows, got {len(times)}")
        return cls(tuple(times), tuple(values), source=str(path))

    def __call__(self, t: float) -> float:
        return _interp_scalar(self.times_s, self.values, t)

    def sample(self, t) -> np.ndarray:
        return np.interp(np.asarray(t, float), self.times_s, self.values)


def _cell(path, line_no, name, row, index):
    where = f"row {line_no}, {name}"
    if index >= len(row) or not row[index].strip():
        raise InputError(path, where, "missing value")
    try:
        x = float(row[index])
    except ValueError:
        raise InputError(path, where, f"not a number ({row[index].strip()!r})") from None
    if not math.isfinite(x):
        raise InputError(path, where, f"not a finite number ({row[index].strip()!r})")
    return x


@dataclass(frozen=True)
class Sum(Signal):
    """The sum of ``terms`` (a tuple of signals)."""

    terms: tuple

    def __post_init__(self):
        object.__setattr__(self, "terms", tuple(self.terms))
        for i, term in enumerate(self.terms):
            if not isinstance(term, Signal):
                raise InputError("Sum", f"terms[{i}]", f"not a signal: {term!r}")

    def __call__(self, t: float) -> float:
        return float(sum(term(t) for term in self.terms))

    def sample(self, t) -> np.ndarray:
        out = np.zeros(np.shape(t))
        for term in self.terms:
            out = out + term.sample(t)
        return out


@dataclass(frozen=True)
class DriverInputs:
    """The three open-loop channels of a manoeuvre, SI: steering-wheel angle [rad] (positive = left,
    ISO 8855), drive torque request at the wheels [N m], total brake torque (sum of all wheels) [N m]."""

    steering_wheel_rad: Signal = Constant(0.0)
    drive_torque_Nm: Signal = Constant(0.0)
    brake_torque_Nm: Signal = Constant(0.0)

    def __call__(self, t: float) -> tuple:
        return self.steering_wheel_rad(t), self.drive_torque_Nm(t), self.brake_torque_Nm(t)
