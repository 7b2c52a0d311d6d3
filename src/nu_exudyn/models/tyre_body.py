"""Tyre bodies: which structure carries the contact law.

``single_point``: the thesis's tyre — the contact acts on the rim directly (massless tyre).
``rigid_ring``:   the MF-Swift structure — a ring (belt + tread; mass, spin inertia) on the rim through
                  in-plane sidewall springs and dampers (x, z, rotation); the contact acts on the ring.
The ring's contact keeps the same law with *residual* stiffnesses, so that sidewall and contact in series
give the tyre set's radial stiffness CFz and longitudinal stiffness CFx:
    1/CFz = 1/kz + 1/Cz_res,   1/CFx = 1/kx + 1/Cx_res,   sigma_res = CFkappa / Cx_res.
The effective rolling radius stays a function of the whole-tyre deflection (rho_total = rho_res Cz_res/CFz
quasi-statically), and a radial-stiffness variation CFza of the whole tyre becomes CFza (kz/(kz-CFz))^2 at
the contact (first order in CFza).
"""
from dataclasses import replace

from ..errors import InputError
from ..params.tyre import TyreParams
from .contact import ContactConstants, ContactLaw
from .nonuniformity import Nonuniformity

TYRE_MODELS = ("single_point", "rigid_ring")


def check_tyre_model(name: str) -> str:
    if name not in TYRE_MODELS:
        raise InputError("tyre model", name, f"unknown tyre model; known: {', '.join(TYRE_MODELS)}")
    return name


def ring_of(tyre: TyreParams):
    if tyre.rigid_ring is None:
        raise InputError(tyre.source_file, "rigid_ring", "this tyre set has no [rigid_ring] block")
    return tyre.rigid_ring


def residual_stiffness(series_total: float, sidewall: float) -> float:
    return series_total * sidewall / (sidewall - series_total)


def ring_contact_law(tyre: TyreParams, nonuniformity: Nonuniformity | None = None) -> ContactLaw:
    """The contact law of the rigid ring: the same law with residual stiffnesses."""
    ring = ring_of(tyre)
    cz = residual_stiffness(tyre.CFz_N_per_m, ring.sidewall_kz_N_per_m)
    cx = residual_stiffness(tyre.CFx_N_per_m, ring.sidewall_kx_N_per_m)
    base = ContactConstants.of(tyre)
    constants = replace(base, CFz0=cz, CFx=cx, sigma=tyre.CFkappa_N / cx, rho_to_total=cz / tyre.CFz_N_per_m)
    scale = (ring.sidewall_kz_N_per_m / (ring.sidewall_kz_N_per_m - tyre.CFz_N_per_m)) ** 2
    return ContactLaw(tyre, nonuniformity, constants=constants, cfza_scale=scale)
