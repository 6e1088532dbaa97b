"""Shared fixtures: the paper's arm and the closed-form 2-link oracle (Spong & Vidyasagar)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from impedance_lab.robot import RobotModel

ROOT = Path(__file__).resolve().parents[1]
PAPER_URDF = ROOT / "urdf" / "puma560_planar.urdf"
CONFIGS = ROOT / "configs"

# The paper's arm (Section 5) and the spec's uniform-rod mass distribution.
M1, M2, L1, L2 = 15.91, 11.36, 0.432, 0.432
LC1, LC2 = L1 / 2, L2 / 2
I1, I2 = M1 * L1**2 / 12, M2 * L2**2 / 12
G0 = 9.81


class TwoLink:
    """Closed-form planar 2R dynamics, gravity along −y (Spong & Vidyasagar, ch. 6)."""

    @staticmethod
    def fk(q):
        c1, s1 = np.cos(q[0]), np.sin(q[0])
        c12, s12 = np.cos(q[0] + q[1]), np.sin(q[0] + q[1])
        return np.array([L1 * c1 + L2 * c12, L1 * s1 + L2 * s12])

    @staticmethod
    def jacobian(q):
        s1, c1 = np.sin(q[0]), np.cos(q[0])
        s12, c12 = np.sin(q[0] + q[1]), np.cos(q[0] + q[1])
        return np.array([[-L1 * s1 - L2 * s12, -L2 * s12], [L1 * c1 + L2 * c12, L2 * c12]])

    @staticmethod
    def jacobian_dot(q, dq):
        s1, c1 = np.sin(q[0]), np.cos(q[0])
        s12, c12 = np.sin(q[0] + q[1]), np.cos(q[0] + q[1])
        w1, w12 = dq[0], dq[0] + dq[1]
        return np.array(
            [
                [-L1 * c1 * w1 - L2 * c12 * w12, -L2 * c12 * w12],
                [-L1 * s1 * w1 - L2 * s12 * w12, -L2 * s12 * w12],
            ]
        )

    @staticmethod
    def params():
        return np.array(
            [
                M1 * LC1**2 + M2 * (L1**2 + LC2**2) + I1 + I2,
                M2 * L1 * LC2,
                M2 * LC2**2 + I2,
                (M1 * LC1 + M2 * L1) * G0,
                M2 * LC2 * G0,
            ]
        )

    @classmethod
    def mass(cls, q):
        p1, p2, p3, _, _ = cls.params()
        c2 = np.cos(q[1])
        return np.array([[p1 + 2 * p2 * c2, p3 + p2 * c2], [p3 + p2 * c2, p3]])

    @classmethod
    def coriolis(cls, q, dq):
        h = cls.params()[1] * np.sin(q[1])
        return h * np.array([[-dq[1], -(dq[0] + dq[1])], [dq[0], 0.0]])

    @classmethod
    def gravity(cls, q):
        _, _, _, p4, p5 = cls.params()
        c1, c12 = np.cos(q[0]), np.cos(q[0] + q[1])
        return np.array([p4 * c1 + p5 * c12, p5 * c12])

    @staticmethod
    def regressor(q, dq, dqr, ddqr):
        """Spong's W(q, q̇, q̇_r, q̈_r) for p = [p1 .. p5]."""
        c1, c2, s2, c12 = np.cos(q[0]), np.cos(q[1]), np.sin(q[1]), np.cos(q[0] + q[1])
        return np.array(
            [
                [
                    ddqr[0],
                    2 * c2 * ddqr[0]
                    + c2 * ddqr[1]
                    - s2 * dq[1] * dqr[0]
                    - s2 * (dq[0] + dq[1]) * dqr[1],
                    ddqr[1],
                    c1,
                    c12,
                ],
                [0.0, c2 * ddqr[0] + s2 * dq[0] * dqr[0], ddqr[0] + ddqr[1], 0.0, c12],
            ]
        )


@pytest.fixture(scope="session")
def paper_robot() -> RobotModel:
    return RobotModel.from_urdf(PAPER_URDF, "tool", ("x", "y"), (0.0, -G0, 0.0))


@pytest.fixture
def rng():
    return np.random.default_rng(20261214)


@pytest.fixture(scope="session")
def two_link() -> type[TwoLink]:
    return TwoLink
