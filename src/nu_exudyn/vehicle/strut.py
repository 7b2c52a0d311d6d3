"""Spring, lookup-table damper and anti-roll coupling of an axle's two struts (sections 3.2, 3.3).

Each strut is one Exudyn spring-damper along its axis whose tension is computed here:
``k (L - L0) + damper(dL/dt) - preload + k_arb/2 ((L - L0) - (L_other - L0_other))``.
The anti-roll term is the thesis's "stiffness multiplied with the difference in the movement of the left
and right strut", read as documented in ``vehicle/bmw_e39.toml`` (energy k_arb (s_L - s_R)^2 / 4). The
other strut's length is read from the system, so the coupling is not in the element Jacobian: static
solves use system-wide numerical differentiation (see ``vehicle.solver.static_settings``).
A strut is measured along a line through two points that stay on its axis (McPherson: the top mount and
the hub's strut point), so the length change is the strut travel whatever the chassis does.
"""
import math

import exudyn as exu

LEFT, RIGHT = 1, -1
_POS = exu.OutputVariableType.Position


class StrutPair:
    def __init__(self, mbs, spring_rate_N_per_m, arb_rate_N_per_m, damper=None):
        self.mbs = mbs
        self.k = float(spring_rate_N_per_m)
        self.k_arb = float(arb_rate_N_per_m)
        self.damper = damper
        self.preload_N = {LEFT: 0.0, RIGHT: 0.0}     # compressive spring force at the design position
        self.connector = {}
        self.length0_m = {}
        self._markers = {}

    def add(self, builder, side, b0, p0, b1, p1):
        """Create the strut of ``side`` between body points p0 (chassis side) and p1 (wheel side)."""
        c = builder.spring_damper(b0, p0, b1, p1, force_function=self._tension(side))
        self.connector[side] = c
        self._markers[side] = self.mbs.GetObject(c)["markerNumbers"]
        self.length0_m[side] = float(self.mbs.GetObjectParameter(c, "referenceLength"))
        return c

    def extension_m(self, side) -> float:
        """Current strut extension L - L0 [m] (negative = compressed, bump)."""
        # from the marker positions: the connector's own output would call its user function (and so
        # this one again); it runs in every residual of the other strut, so plain floats, not numpy
        # (and a diverging state gives inf, not numpy's overflow warning)
        m0, m1 = self._markers[side]
        out = self.mbs.GetMarkerOutput
        return math.dist(out(m0, _POS).tolist(), out(m1, _POS).tolist()) - self.length0_m[side]

    def _tension(self, side):
        # a user function of every residual: the constants bound once (the preload is looked up per call:
        # the calibration sets it after the struts exist)
        k, half_arb, damper, other = self.k, 0.5 * self.k_arb, self.damper, -side
        connector, extension = self.connector, self.extension_m

        def tension(dL, dL_t):
            f = k * dL - self.preload_N[side]
            if damper is not None:
                f += damper.force(dL_t)
            if half_arb and other in connector:
                f += half_arb * (dL - extension(other))
            return f
        return tension
