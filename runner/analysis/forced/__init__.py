"""Forced-dynamics numerics of a PendulumJoint driven by T cos(w t + phase), one module per algorithm.

- ``phase_integration``: whole forcing periods in the forcing phase tau = w t (batched RK4 or DOP853)
- ``poincare``: stroboscopic (Poincare) points, when they repeat, how far they are from the orbit
- ``measures``: steady-state measures of a settled response (amplitude, first harmonic, phase)
- ``variational``: the joint with its tangent vector or fundamental matrix (Lyapunov, Floquet, Newton)
- ``shooting``: Newton shooting on the stroboscopic map (the period-1 orbit next to a state)
- ``settling``: integrate until the transient is over (fixed, adaptive, shooting, until repeating)
- ``sweep``: quasi-static up/down sweeps of the forcing frequency or amplitude, the state carried
- ``period_lanes``: the lane-set interface the sweeps, forced runs and basin maps run on (native RK4 or an FMU)
- ``period_map``: Floquet multipliers from any engine's period map by central differences
- ``fmu_periods``: the FMU's engine (lanes of one FMU instance)
- ``jumps``: a sweep's jump bracketed past its grid by bisection in w

Harmonic balance and its arclength continuation are in runner.analysis.hbm / mhbm; Lyapunov
exponents in runner.analysis.lyapunov.
"""

# rad/s: how finely ``jumps`` brackets a jump by default; here, not in jumps, so that the frequency_sweep
# study schema reads it without importing the integrators (numba) that jumps needs
DEFAULT_RESOLUTION = 1e-3
