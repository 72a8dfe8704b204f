"""The joint with its linearisation along the trajectory: a tangent vector, or the fundamental matrix.

dX/dt = J X with J = [[0, 1], [-f'(theta), -B / I]] and f' the model core's tangent stiffness;
the Lyapunov exponent advances one tangent vector, Floquet multipliers and Newton shooting the
whole 2x2 matrix (columns X e1, X e2 stored as (X11, X21, X12, X22)). The numpy path: where the
compiled tangent kernels cover the joint (fmu_src.model.compiled_tangent) those run instead, and
these stay as the reference they are tested against and for joints the kernels do not know.
"""

from __future__ import annotations

import numpy as np

from fmu_src.model import PendulumJoint, tangent_stiffness


def variational_rhs(joint: PendulumJoint):
    """rhs of (theta, omega, d_theta, d_omega): the joint and its linearisation along the trajectory."""

    def rhs(t, y):
        base = joint.rhs(t, y[:2])
        k = tangent_stiffness(joint, y[0])
        dacc = -(k * y[2] + joint.damping / joint.inertia * y[3])
        return np.concatenate([base, y[3:4], dacc[None]], axis=0)

    return rhs


def monodromy_rhs(joint: PendulumJoint):
    """rhs of (theta, omega, X11, X21, X12, X22): the joint and its fundamental matrix X (dX/dt = J X)."""

    def rhs(t, y):
        base = joint.rhs(t, y[:2])
        k = tangent_stiffness(joint, y[0])
        b0 = joint.damping / joint.inertia
        return np.concatenate([base, y[3:4], -(k * y[2] + b0 * y[3])[None], y[5:6], -(k * y[4] + b0 * y[5])[None]],
                              axis=0)

    return rhs
