"""Solver settings shared by every builder of the car (the K&C rig, the full vehicle, its eigen-analysis).

They live here, below the rigs, so that the vehicle's own modules need no rig to solve.
"""
import exudyn as exu


def static_settings() -> exu.SimulationSettings:
    """Fresh, quiet static-solver settings. System-wide differentiation puts the anti-roll coupling
    (one strut's force depends on the other's length) into the Jacobian."""
    ss = exu.SimulationSettings()
    st = ss.staticSolver
    st.verboseMode = 0
    st.useLoadFactor = False          # the strut preload is not ramped, so neither are the pad loads
    st.newton.relativeTolerance = 1e-10
    st.newton.absoluteTolerance = 1e-12
    st.newton.maxIterations = 50
    st.newton.numericalDifferentiation.doSystemWideDifferentiation = True
    ss.solution.file.write = False
    return ss
