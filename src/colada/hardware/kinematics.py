"""Franka FR3 kinematics and limits, from Franka's published robot specification.

The FR3 shares the Panda's Denavit-Hartenberg parameters (Craig's convention) but has its own
joint limits. Forward kinematics lets joint-position commands be checked against the workspace
box before they reach the robot, without a connection.
"""

from __future__ import annotations

import numpy as np

# Joint position limits (rad) and velocity limits (rad/s) of the FR3.
FR3_Q_MIN = np.array([-2.7437, -1.7837, -2.9007, -3.0421, -2.8065, 0.5445, -3.0159])
FR3_Q_MAX = np.array([2.7437, 1.7837, 2.9007, -0.1518, 2.8065, 4.5169, 3.0159])
FR3_DQ_MAX = np.array([2.62, 2.62, 2.62, 2.62, 5.26, 4.18, 5.26])
# The "ready" pose Franka's examples move to first.
FR3_READY = np.array([0.0, -np.pi / 4, 0.0, -3 * np.pi / 4, 0.0, np.pi / 2, np.pi / 4])

# (a, d, alpha) per joint, then the flange; the Franka Hand's fingertip centre is 0.1034 m
# along the flange z axis, rotated -45 degrees about it.
_DH = (
    (0.0, 0.333, 0.0),
    (0.0, 0.0, -np.pi / 2),
    (0.0, 0.316, np.pi / 2),
    (0.0825, 0.0, np.pi / 2),
    (-0.0825, 0.384, -np.pi / 2),
    (0.0, 0.0, np.pi / 2),
    (0.088, 0.0, np.pi / 2),
)
FLANGE_D = 0.107
HAND_TCP_D = 0.1034


def _craig(a: float, d: float, alpha: float, theta: float) -> np.ndarray:
    ca, sa, ct, st = np.cos(alpha), np.sin(alpha), np.cos(theta), np.sin(theta)
    return np.array(
        [
            [ct, -st, 0.0, a],
            [st * ca, ct * ca, -sa, -d * sa],
            [st * sa, ct * sa, ca, d * ca],
            [0.0, 0.0, 0.0, 1.0],
        ]
    )


def forward_kinematics(q: np.ndarray, tcp_offset: float = HAND_TCP_D) -> np.ndarray:
    """The 4x4 pose of the fingertip centre in the base frame for joint angles `q` [7]."""
    q = np.asarray(q, dtype=np.float64).ravel()
    if q.shape != (7,):
        raise ValueError(f"FR3 joint vector must have 7 entries, got {q.shape}")
    T = np.eye(4)
    for (a, d, alpha), theta in zip(_DH, q):
        T = T @ _craig(a, d, alpha, float(theta))
    T = T @ _craig(0.0, FLANGE_D, 0.0, 0.0)
    hand = _craig(0.0, tcp_offset, 0.0, -np.pi / 4)
    return T @ hand


def within_joint_limits(q: np.ndarray, margin: float = 0.0) -> bool:
    """Whether every joint is inside the FR3's limits shrunk by `margin` rad."""
    q = np.asarray(q, dtype=np.float64)
    return bool(np.all(q >= FR3_Q_MIN + margin) and np.all(q <= FR3_Q_MAX - margin))
