"""One place for how the rigs call Exudyn's explicit solver (fresh settings every run, quiet, no files)."""
import math

import exudyn as exu
import exudyn.solver

# Recording every step into a sensor allocates once per step; Exudyn then prints a "memory allocations"
# hint on long runs. We record on purpose (the analysis resamples by angle), so the hint is noise.
exudyn.solver.solverCheckMemoryAllocationsThreshold = 10**15


def solve_dopri5(mbs, t_end: float, h_max: float, solver, what: str):
    """Integrate the assembled ``mbs`` over [0, t_end] with adaptive DOPRI5, steps capped at h_max."""
    ss = exu.SimulationSettings()
    ti = ss.timeIntegration
    ti.endTime = t_end
    ti.numberOfSteps = max(1, int(math.ceil(t_end / h_max)))
    ti.automaticStepSize = True
    ti.relativeTolerance = solver.relative_tolerance
    ti.absoluteTolerance = solver.absolute_tolerance
    ti.verboseMode = 0
    ss.solution.file.write = False
    ss.solution.sensors.writePeriod = 0.0
    if not mbs.SolveDynamic(ss, solverType=exu.DynamicSolverType.DOPRI5):
        raise RuntimeError(f"Exudyn DOPRI5 failed ({what})")
