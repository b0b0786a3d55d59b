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


JOINT_MARGIN = 0.02  # rad kept clear of the FR3's joint limits


def position_jacobian(q: np.ndarray, eps: float = 1e-6) -> np.ndarray:
    """d(fingertip position)/dq, 3x7, by central differences of the forward kinematics."""
    J = np.zeros((3, 7))
    for j in range(7):
        dq = np.zeros(7)
        dq[j] = eps
        J[:, j] = (forward_kinematics(q + dq)[:3, 3] - forward_kinematics(q - dq)[:3, 3]) / (
            2 * eps
        )
    return J


def quat_xyzw(R: np.ndarray) -> np.ndarray:
    """A rotation matrix as a unit quaternion (x, y, z, w)."""
    w = np.sqrt(max(0.0, 1.0 + R[0, 0] + R[1, 1] + R[2, 2])) / 2
    x = np.sqrt(max(0.0, 1.0 + R[0, 0] - R[1, 1] - R[2, 2])) / 2
    y = np.sqrt(max(0.0, 1.0 - R[0, 0] + R[1, 1] - R[2, 2])) / 2
    z = np.sqrt(max(0.0, 1.0 - R[0, 0] - R[1, 1] + R[2, 2])) / 2
    x = np.copysign(x, R[2, 1] - R[1, 2])
    y = np.copysign(y, R[0, 2] - R[2, 0])
    z = np.copysign(z, R[1, 0] - R[0, 1])
    q = np.array([x, y, z, w])
    return q / np.linalg.norm(q)


def rotvec_matrix(v: np.ndarray) -> np.ndarray:
    """The rotation matrix of a rotation vector (Rodrigues)."""
    theta = float(np.linalg.norm(v))
    if theta < 1e-12:
        return np.eye(3)
    k = np.asarray(v, dtype=np.float64) / theta
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + np.sin(theta) * K + (1 - np.cos(theta)) * K @ K


def matrix_rotvec(R: np.ndarray) -> np.ndarray:
    """The rotation vector of a rotation matrix (angles below pi)."""
    c = np.clip((np.trace(R) - 1) / 2, -1.0, 1.0)
    theta = float(np.arccos(c))
    if theta < 1e-9:
        return np.zeros(3)
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    return w * theta / (2 * np.sin(theta))


def pose_ik(
    q0: np.ndarray, position: np.ndarray, rotation: np.ndarray, iters: int = 30
) -> np.ndarray:
    """Joint angles near `q0` putting the fingertips at `position` with orientation `rotation`
    (damped least squares on the FR3's forward kinematics, joint limits respected)."""
    q = np.asarray(q0, dtype=np.float64).copy()
    lo, hi = FR3_Q_MIN + JOINT_MARGIN, FR3_Q_MAX - JOINT_MARGIN
    for _ in range(iters):
        T = forward_kinematics(q)
        err = np.concatenate([position - T[:3, 3], matrix_rotvec(rotation @ T[:3, :3].T)])
        if np.linalg.norm(err) < 1e-6:
            break
        J = np.zeros((6, 7))
        for j in range(7):
            dq = np.zeros(7)
            dq[j] = 1e-6
            Tp, Tm = forward_kinematics(q + dq), forward_kinematics(q - dq)
            J[:3, j] = (Tp[:3, 3] - Tm[:3, 3]) / 2e-6
            J[3:, j] = matrix_rotvec(Tp[:3, :3] @ Tm[:3, :3].T) / 2e-6
        q = np.clip(q + J.T @ np.linalg.solve(J @ J.T + 1e-4 * np.eye(6), err), lo, hi)
    return q
