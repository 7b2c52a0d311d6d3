"""Tyre bodies: which structure carries the contact law (Chrono's ``ChTire`` in spirit).

A tyre body sits on a carrier -- the rim, whose in-plane coordinates are (x forward, z up, theta spin)
-- and says:
  * the contact law it carries (:attr:`TyreBody.law`, always :class:`~.contact.ContactLaw`),
  * its own in-plane coordinates (:attr:`TyreBody.coordinates`, absolute displacements like the
    carrier's, so that a rig can stack them after its own),
  * mass / stiffness / damping of the block [carrier x, z, theta, own coordinates...]
    (:meth:`TyreBody.matrices`): what the body adds to a rig's equations,
  * on which coordinates of that block the contact force acts (:attr:`TyreBody.contact_slots`),
  * the mass and spin inertia it takes from the wheel (:attr:`TyreBody.mass_kg`,
    :attr:`TyreBody.spin_inertia_kgm2`): the wheel data include the whole tyre,
  * the force it puts on the rim (:meth:`TyreBody.rim_force`: what an axle or a hub measures),
  * how it attaches to a wheel of the full car (:meth:`TyreBody.attach`).

Bodies:
``single_point``: the thesis's tyre -- the contact acts on the rim directly (massless tyre).
``rigid_ring``:   the MF-Swift structure -- a ring (belt + tread; mass, spin inertia) on the rim through
                  in-plane sidewall springs and dampers (x, z, rotation); the contact acts on the ring.
The ring's contact keeps the same law with *residual* stiffnesses, so that sidewall and contact in series
give the tyre set's radial stiffness CFz and longitudinal stiffness CFx:
    1/CFz = 1/kz + 1/Cz_res,   1/CFx = 1/kx + 1/Cx_res,   sigma_res = CFkappa / Cx_res.
The effective rolling radius stays a function of the whole-tyre deflection (rho_total = rho_res Cz_res/CFz
quasi-statically), and a radial-stiffness variation CFza of the whole tyre becomes CFza (kz/(kz-CFz))^2 at
the contact (first order in CFza).

A new body is one subclass here plus one line in ``_BODIES``.
"""
from dataclasses import dataclass, replace
import numpy as np

from ..errors import InputError
from ..params.tyre import TyreParams
from .contact import ContactConstants, ContactLaw
from .nonuniformity import Nonuniformity

#: the carrier's in-plane coordinates, the first three rows of every body's block
CARRIER = ("x", "z", "theta")
#: sidewall stiffness of the ring on the car in the directions the in-plane model has none (lateral,
#: tilt, steer): stiff enough to move with the rim (lateral ring mode ~300 Hz), soft enough for the 1 ms
#: implicit step, whose numerical damping takes those modes out
RING_LOCK_N_PER_M = 2.0e7
RING_LOCK_NM_PER_RAD = 2.0e6


class TyreBody:
    """The interface; a body is built from a tyre set and a non-uniformity (see :func:`tyre_body`)."""

    name = ""
    coordinates: tuple = ()          # own in-plane coordinates (x, z, theta of the body), absolute
    contact_slots = (0, 1, 2)        # block rows (x, z, theta) where the contact force acts

    def __init__(self, tyre: TyreParams, nonuniformity: Nonuniformity | None = None,
                 law: ContactLaw | None = None):
        self.tyre = tyre
        self.law = law if law is not None else self.contact_law(tyre, nonuniformity)
        self.nonuniformity = self.law.nonuniformity

    # ---- what the body is ----------------------------------------------------------------------
    @staticmethod
    def contact_law(tyre: TyreParams, nonuniformity: Nonuniformity | None) -> ContactLaw:
        return ContactLaw(tyre, nonuniformity)

    mass_kg = 0.0                    # taken from the wheel's mass
    spin_inertia_kgm2 = 0.0          # taken from the wheel's spin inertia

    def matrices(self):
        """(M, K, D) of the block [carrier x, z, theta, own coordinates]: the carrier rows hold only what
        the body adds to the carrier (its sidewalls), never the carrier's own mass."""
        n = 3 + len(self.coordinates)
        return np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n))

    def static_state(self, Fz_N: float, Omega: float):
        """(own coordinates, their rates) relative to the carrier's, rolling freely at spin rate Omega
        under the radial load Fz_N."""
        return [], []

    def static_lift(self, Fz_N: float) -> float:
        """Height of the contact body's centre above the rim centre under the radial load Fz_N [m]."""
        return 0.0

    def decay_rates(self) -> list:
        """Decay rates [1/s] of the body's own modes on a fixed rim (how long its transient lasts)."""
        return []

    def stagger_limit_s(self, relaxation_rate_per_s: float) -> float:
        """The largest step [s] at which the full car's slip update (vehicle.rolling: staggered, with the
        longitudinal force's dependence on the end-of-step spin rate and wheel-centre speed implicit) keeps
        the body's own modes stable, at the slip relaxation rate V / sigma [1/s]; inf: no bound of its own.
        Both bodies have none now: the rigid ring's ~117 Hz spin / slip mode, which bounded the fully
        staggered update (0.16 ms at 5 km/h, 0.25 ms at 20 km/h; at 1 ms its spin reversed within 0.25 s
        at 20 km/h, issue 15 item 5), decays on the car at 1 and 5 km/h at 1, 1.25 and 2.5 ms (1.0-2.1 1/s,
        measured from the rolling start); with only the spin rate implicit the ring car still diverged at
        1 km/h and 1 ms. A body whose own loop a staggered part bounds says so here."""
        return float("inf")

    # ---- forces ---------------------------------------------------------------------------------
    def contact(self, phi, Omega, vx, r, u):
        """Forces on the contact body (Fx, Fz, du/dt, My): the law at the body's state plus the body load
        of the non-uniformity (a mass unbalance's centrifugal force, a tread force with its moment about
        the spin axis), which acts on the body that carries the tread; r is that body's centre height."""
        Fx, Fz, dudt, My = self.law(phi, Omega, vx, r, u)
        if self.nonuniformity.loads_body:
            ux, uz, um = self.nonuniformity.body_load(phi, Omega, r)
            Fx, Fz, My = Fx + ux, Fz + uz, My + um
        return Fx, Fz, dudt, My

    def contact_arrays(self, phi, Omega, vx, r, u):
        """:meth:`contact`'s Fx, Fz over state arrays (for post-processing)."""
        f = self.law.evaluate(phi, Omega, vx, r, u)
        ux, uz, _ = self.nonuniformity.body_load(np.asarray(phi, float), np.asarray(Omega, float),
                                                 np.asarray(r, float))
        return f["Fx_N"] + ux, f["Fz_N"] + uz

    def rim_force(self, q_block, v_block, Fx_contact, Fz_contact):
        """Force (x, z) the body puts on the rim, over arrays: rows of ``q_block``/``v_block`` are the
        block's coordinates (carrier x, z, theta, own...; a fixed carrier coordinate is 0); the contact
        forces are those of :meth:`contact` in the same datum as the coordinates."""
        _, K, D = self.matrices()
        q, v = np.asarray(q_block, float), np.asarray(v_block, float)
        elastic = -(np.tensordot(K[:2], q, 1) + np.tensordot(D[:2], v, 1))
        on_rim = self.contact_slots[0] < 3
        return (elastic[0] + (Fx_contact if on_rim else 0.0), elastic[1] + (Fz_contact if on_rim else 0.0))

    # ---- the full car ---------------------------------------------------------------------------
    def attach(self, carrier: "WheelCarrier") -> "WheelCarrier":
        """Put the body on a wheel of the full car; returns the carrier the contact acts on."""
        return carrier


@dataclass
class WheelCarrier:
    """What a body on the full car is attached to, or what its contact acts on: an Exudyn rigid body
    (locked to the hub: its spin is the separate coordinate ``spin_node``) and the spin's inertia.
    ``masses``: (node, mass [kg]) of every body of the corner below the hub, for the hub force."""

    builder: object                  # vehicle.build.Builder
    body: int
    node: int
    spin_node: int
    spin_inertia_kgm2: float
    masses: tuple = ()
    #: callable(mbs, wheel_coordinates, Fz_N, speed_mps, Omega) setting the body's initial state, or None
    initial_state: object = None


class SinglePoint(TyreBody):
    """The thesis's single-point tyre: no body of its own, the contact acts on the rim."""

    name = "single_point"


class RigidRing(TyreBody):
    """The rigid ring on in-plane sidewall springs/dampers; the contact (residual stiffnesses) on the ring."""

    name = "rigid_ring"
    coordinates = ("ring_x", "ring_z", "ring_rot")
    contact_slots = (3, 4, 5)

    def __init__(self, tyre: TyreParams, nonuniformity: Nonuniformity | None = None,
                 law: ContactLaw | None = None):
        self.ring = ring_of(tyre)
        super().__init__(tyre, nonuniformity, law)

    @staticmethod
    def contact_law(tyre, nonuniformity):
        return ring_contact_law(tyre, nonuniformity)

    @property
    def mass_kg(self):
        return self.ring.ring_mass_kg

    @property
    def spin_inertia_kgm2(self):
        return self.ring.ring_Iyy_kgm2

    def matrices(self):
        r = self.ring
        M = np.diag([0.0, 0.0, 0.0, r.ring_mass_kg, r.ring_mass_kg, r.ring_Iyy_kgm2])
        K, D = np.zeros((6, 6)), np.zeros((6, 6))
        for mat, rates in ((K, (r.sidewall_kx_N_per_m, r.sidewall_kz_N_per_m, r.sidewall_krot_Nm_per_rad)),
                           (D, (r.sidewall_cx_Ns_per_m, r.sidewall_cz_Ns_per_m, r.sidewall_crot_Nms_per_rad))):
            for i, k in enumerate(rates):
                couple(mat, i, 3 + i, k)
        return M, K, D

    def static_state(self, Fz_N, Omega):
        # the road pushes the ring up against the sidewalls; the ring spins with the rim
        return [0.0, self.static_lift(Fz_N), 0.0], [0.0, 0.0, Omega]

    def static_lift(self, Fz_N):
        return Fz_N / self.ring.sidewall_kz_N_per_m

    def decay_rates(self):
        r = self.ring
        return [r.sidewall_cx_Ns_per_m / (2 * r.ring_mass_kg), r.sidewall_crot_Nms_per_rad / (2 * r.ring_Iyy_kgm2)]

    def attach(self, carrier: WheelCarrier) -> WheelCarrier:
        """A ring body at the wheel centre (mass, tilt inertia; its spin is a ``Node1D`` as the wheel's)
        on the wheel through sidewalls in the wheel's frame: x and z springs/dampers, stiff elsewhere
        (the in-plane ring has no lateral or tilt freedom); the spin through the rotational sidewall."""
        from exudyn.itemInterface import (MarkerNodeCoordinate, Node1D, ObjectConnectorCoordinateSpringDamper,
                                          ObjectRotationalMass1D, VObjectRotationalMass1D)
        b, r = carrier.builder, self.ring
        mbs = b.mbs
        centre = b.reference(carrier.body)
        tilt = 0.5 * r.ring_Iyy_kgm2            # a thin ring: Ixx = Izz = Iyy / 2
        body = b.body(f"ring_{carrier.body}", r.ring_mass_kg, (tilt, tilt * 1e-3, tilt), centre)
        K = np.diag([r.sidewall_kx_N_per_m, RING_LOCK_N_PER_M, r.sidewall_kz_N_per_m,
                     RING_LOCK_NM_PER_RAD, RING_LOCK_NM_PER_RAD, RING_LOCK_NM_PER_RAD])
        D = np.diag([r.sidewall_cx_Ns_per_m, 1e-4 * RING_LOCK_N_PER_M, r.sidewall_cz_Ns_per_m,
                     1e-4 * RING_LOCK_NM_PER_RAD, 1e-4 * RING_LOCK_NM_PER_RAD, 1e-4 * RING_LOCK_NM_PER_RAD])
        # useGlobalFrame=False: displacements in the wheel's frame (x, z along the wheel's axes)
        mbs.CreateRigidBodySpringDamper(itemNumbers=[carrier.body, body], stiffness=K, damping=D,
                                        useGlobalFrame=False, show=False)
        spin = mbs.AddNode(Node1D(referenceCoordinates=[0.0], initialCoordinates=[0.0], initialVelocities=[0.0]))
        mbs.AddObject(ObjectRotationalMass1D(nodeNumber=spin, inertia=r.ring_Iyy_kgm2,
                                             visualization=VObjectRotationalMass1D(show=False)))
        markers = [mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=n, coordinate=0)) for n in (carrier.spin_node, spin)]
        mbs.AddObject(ObjectConnectorCoordinateSpringDamper(markerNumbers=markers,
                                                            stiffness=r.sidewall_krot_Nm_per_rad,
                                                            damping=r.sidewall_crot_Nms_per_rad))
        node = b.node(body)

        def initial_state(mbs_, wheel_q, Fz_N, speed_mps, Omega):
            """The wheel's settled coordinates (the same reference position), the ring raised by its
            static sidewall deflection, moving with the wheel."""
            q = [float(x) for x in wheel_q]
            q[2] += self.static_lift(Fz_N)
            v = [0.0] * len(q)
            v[0] = float(speed_mps)
            mbs_.SetNodeParameter(node, "initialCoordinates", q)
            mbs_.SetNodeParameter(node, "initialVelocities", v)

        return WheelCarrier(builder=b, body=body, node=node, spin_node=spin, spin_inertia_kgm2=r.ring_Iyy_kgm2,
                            masses=((node, r.ring_mass_kg),), initial_state=initial_state)


_BODIES = {cls.name: cls for cls in (SinglePoint, RigidRing)}
TYRE_MODELS = tuple(_BODIES)


def check_tyre_model(name: str) -> str:
    if name not in _BODIES:
        raise InputError("tyre model", name, f"unknown tyre model; known: {', '.join(TYRE_MODELS)}")
    return name


def tyre_body(name: str, tyre: TyreParams, nonuniformity: Nonuniformity | None = None) -> TyreBody:
    """The tyre body registered under ``name`` (one of :data:`TYRE_MODELS`) for a tyre set."""
    return _BODIES[check_tyre_model(name)](tyre, nonuniformity)


def couple(mat, i, j, k):
    """Add a spring (or damper) k between coordinates i and j of a matrix."""
    mat[i, i] += k
    mat[j, j] += k
    mat[i, j] -= k
    mat[j, i] -= k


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
