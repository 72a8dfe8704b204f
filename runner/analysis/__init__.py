"""Derived quantities from parameters or time series: forced-dynamics numerics (``forced``), harmonic
balance, periods, Lyapunov exponents, basins, damping identification, cable-law fits, actuator power."""
