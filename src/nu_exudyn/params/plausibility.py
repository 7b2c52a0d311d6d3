"""Physical plausibility of parameter values, checked when a file is read (before any simulation).

Two kinds of check, each an :class:`~nu_exudyn.errors.InputError` naming the file, the key and the
likely slip:

1. **Bands by unit suffix** (:func:`check_band`, called by every ``take_number`` of the TOML loaders):
   the key's last component ends in a unit (``_kg``, ``_kgm2``, ``_N_per_m``, ...) and ``|value|`` must lie
   in that unit's band below. The bands are wide -- from the lightest part of a car to a heavy truck -- so
   that only a wrong unit or a typing slip falls outside. Zero is always allowed (it means "absent"
   where a loader permits it; positivity is the loader's own check).

   ========================  =====================  ==============================================
   suffix                    band of ``|value|``      why
   ========================  =====================  ==============================================
   ``_kg``                   1e-3 .. 1e5 kg          a 1 g part .. a loaded truck
   ``_kgm2``                 1e-6 .. 1e6 kg m^2      a small link .. a truck body in yaw
   ``_N_per_m``              1 .. 1e10 N/m           a soft mount .. a rigid bushing
   ``_Nm_per_rad``           1e-3 .. 1e9 N m/rad
   ``_Ns_per_m``             0 .. 1e7 N s/m
   ``_Nms_per_rad``          0 .. 1e7 N m s/rad
   ``_rad``                  0 .. 2 pi               more is degrees written in a ``_rad`` key
   ``_deg``                  0 .. 360 deg            (a ``_deg`` key holding radians is not detectable)
   ``steering_wheel..._rad``  0 .. 8 pi              a steering wheel turns up to 4 turns lock to lock
   ``steering_wheel..._deg``  0 .. 1440 deg          (the only angles allowed past one turn)
   ``_kmh``                  0 .. 400 km/h           road vehicles
   ``_mps``                  0 .. 400/3.6 m/s        road vehicles
   ``_mps2``                 0 .. 200 m/s^2          20 g (gravity in cm/s^2 would be 981)
   ========================  =====================  ==============================================

2. **Tyre rules** (:func:`check_tyre`, called by :func:`nu_exudyn.params.tyre.load_tyre`):

   * free radius 0.15 .. 1.5 m (a scooter .. an earth-mover tyre); nominal load 100 .. 1e5 N;
   * radial stiffness CFz 2e4 .. 1e7 N/m and the static deflection Fz0/CFz at most 25 % of the free
     radius (a loaded tyre deflects some 3-8 %): ``CFz_N_per_m = 190`` (kN/m written for N/m) deflects
     15.8 m on a 0.325 m tyre;
   * longitudinal carcass stiffness CFx 1e4 .. 1e8 N/m; relaxation length sigma_kappa = CFkappa/CFx
     1 mm .. 2 m (the tread cannot lag more than a few contact lengths);
   * effective rolling radius 0.8 .. 1.02 of the free radius; eta 0 .. 2;
   * runout amplitude rc at most 2 cm, stiffness variation CFza below CFz;
   * wheel spin inertia 0.05 .. 50 kg m^2.
"""
import math
import re

from ..errors import InputError

# a steering-wheel angle may pass one turn: lock to lock is at most 4 turns (2 either way on most cars)
STEERING_WHEEL_TURNS = 4.0
# suffix -> (lowest nonzero |value|, highest |value|)
BANDS = {
    "kg": (1e-3, 1e5), "kgm2": (1e-6, 1e6), "N_per_m": (1.0, 1e10), "Nm_per_rad": (1e-3, 1e9),
    "Ns_per_m": (0.0, 1e7), "Nms_per_rad": (0.0, 1e7), "rad": (0.0, 2.0 * math.pi), "deg": (0.0, 360.0),
    "kmh": (0.0, 400.0), "mps": (0.0, 400.0 / 3.6), "mps2": (0.0, 200.0),
}
_HINTS = {
    "rad": "an angle in a _rad key above 2 pi: degrees written for radians?",
    "kmh": "above any road vehicle: m/s or a typing slip?",
    "mps": "above any road vehicle (400 km/h): km/h written for m/s?",
}
# longest suffix first, so that _Nms_per_rad is not read as _rad; "_per_rad"/"_per_deg" rates are not angles
_SUFFIX = re.compile(r"_(Nms_per_rad|Nm_per_rad|Ns_per_m|N_per_m|kgm2|kg|kmh|mps2|mps|rad|deg)$")
_RATE = re.compile(r"_per_(rad|deg)$")


def _unit_of(key) -> str | None:
    last = re.sub(r"\[\d+\]", "", str(key)).rsplit(".", 1)[-1]
    m = _SUFFIX.search(last)
    if m is None:
        return None
    unit = m.group(1)
    if unit in ("rad", "deg") and _RATE.search(last):
        return None
    return unit


def check_band(path, key, value) -> None:
    """InputError if ``value`` lies outside the band of the unit in ``key`` (module docstring)."""
    unit = _unit_of(key)
    if unit is None or value == 0.0:
        return
    lo, hi = BANDS[unit]
    if unit in ("rad", "deg") and "steering_wheel" in str(key):
        hi *= STEERING_WHEEL_TURNS
    mag = abs(value)
    if lo <= mag <= hi:
        return
    hint = _HINTS.get(unit) or ("too large: a unit prefix slipped (k, M)?" if mag > hi
                                 else "too small: a unit prefix slipped (k, m, g)?")
    raise InputError(path, key, f"{value!r} is outside the physical band {lo:g} .. {hi:g} ({hint})")


def _outside(path, key, value, lo, hi, hint):
    if not lo <= value <= hi:
        raise InputError(path, key, f"{value!r} is outside the physical band {lo:g} .. {hi:g} ({hint})")


def check_tyre(path, v) -> None:
    """The tyre rules of the module docstring on the loaded values ``v`` (a dict of TyreParams fields)."""
    _outside(path, "rf0_m", v["rf0_m"], 0.15, 1.5, "free radius in mm or a diameter?")
    _outside(path, "Fz0_N", v["Fz0_N"], 100.0, 1e5, "nominal load in kN or kg?")
    deflection = v["Fz0_N"] / v["CFz_N_per_m"]
    if deflection > 0.25 * v["rf0_m"] or not 2e4 <= v["CFz_N_per_m"] <= 1e7:
        slip = (" (kN/m written for N/m?)" if 2e4 <= 1e3 * v["CFz_N_per_m"] <= 1e7 else "")
        raise InputError(path, "CFz_N_per_m",
                         f"static deflection Fz0/CFz = {deflection:.4g} m on a {v['rf0_m']:g} m free radius "
                         f"(physical: CFz 2e4 .. 1e7 N/m, deflection <= 25 % of the radius){slip}")
    _outside(path, "CFx_N_per_m", v["CFx_N_per_m"], 1e4, 1e8, "kN/m written for N/m?")
    sigma = v["CFkappa_N"] / v["CFx_N_per_m"]
    if not 1e-3 <= sigma <= 2.0:
        raise InputError(path, "CFkappa_N", f"relaxation length CFkappa/CFx = {sigma:.4g} m outside 0.001 .. 2 m "
                         "(CFkappa is a force per unit slip [N], CFx a stiffness [N/m])")
    if v.get("re0_m") is not None:
        _outside(path, "re0_m", v["re0_m"], 0.8 * v["rf0_m"], 1.02 * v["rf0_m"],
                 "the effective rolling radius lies just below the free radius")
    if v.get("eta") is not None:
        _outside(path, "eta", v["eta"], 0.0, 2.0, "eta = -dre/drho is of order 0.3 .. 1")
    _outside(path, "rc_m", v["rc_m"], 0.0, 0.02, "runout in mm written for m?")
    if v["CFza_N_per_m"] >= v["CFz_N_per_m"]:
        raise InputError(path, "CFza_N_per_m", f"stiffness variation {v['CFza_N_per_m']!r} N/m must stay below "
                         f"CFz_N_per_m = {v['CFz_N_per_m']!r} (the radial stiffness would vanish)")
    for key in ("Iw_nonuniformity_kgm2", "Iw_axle_height_kgm2"):
        _outside(path, key, v[key], 0.05, 50.0, "wheel spin inertia of a road wheel")
