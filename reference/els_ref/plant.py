"""The plants: the two-link arm (model spec §1) and the CyberShip II vessel
(docs/model-readings.md, "The second plant"), each with its reference trajectory
and its deterministic disturbance τ_det."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

Vec = NDArray[np.float64]


@dataclass(frozen=True)
class TwoLinkArm:
    """The planar two-link arm of eq. (1), parameters as in model spec §1."""

    m1: float = 1.6
    m2: float = 0.8
    L1: float = 0.4
    l1: float = 0.25
    l2: float = 0.15
    mu1: float = 0.0853
    mu2: float = 0.024
    g: float = 9.81
    n: int = 2

    def mass_matrix(self, q: Vec) -> Vec:
        """M(q), eq. (47) as read in model spec §7."""
        c2 = math.cos(q[1])
        m12 = self.m2 * (self.l2**2 + self.L1 * self.l2 * c2) + self.mu2
        m11 = (self.m1 * self.l1**2 + self.m2 * (self.L1**2 + self.l2**2 + 2 * self.L1 * self.l2 * c2)
               + self.mu1 + self.mu2)
        return np.array([[m11, m12], [m12, self.m2 * self.l2**2 + self.mu2]])

    def coriolis_times_dq(self, q: Vec, dq: Vec) -> Vec:
        """C(q, q̇) q̇ with C = [[-h q̇2, -h (q̇1 + q̇2)], [h q̇1, 0]]."""
        h = self.m2 * self.L1 * self.l2 * math.sin(q[1])
        return np.array([-h * dq[1] * dq[0] - h * (dq[0] + dq[1]) * dq[1], h * dq[0] * dq[0]])

    def gravity(self, q: Vec) -> Vec:
        """G(q), eq. (49)."""
        c12 = math.cos(q[0] + q[1])
        return np.array([(self.m1 * self.l1 + self.m2 * self.L1) * self.g * math.cos(q[0])
                         + self.m2 * self.l2 * self.g * c12,
                         self.m2 * self.l2 * self.g * c12])

    def friction(self, q: Vec, dq: Vec) -> Vec:
        """F(q, q̇) = 0.5 [tanh q̇1, tanh q̇2 cos(q1 + q2)], eq. (50)."""
        return 0.5 * np.array([math.tanh(dq[0]), math.tanh(dq[1]) * math.cos(q[0] + q[1])])

    def acceleration(self, q: Vec, dq: Vec, force: Vec) -> Vec:
        """q̈ from M q̈ + C q̇ + G + F = force (force = τ + τ_d)."""
        rhs = force - self.coriolis_times_dq(q, dq) - self.gravity(q) - self.friction(q, dq)
        return np.linalg.solve(self.mass_matrix(q), rhs)

    @staticmethod
    def reference(t: float) -> tuple[Vec, Vec, Vec]:
        """q_d = [sin 0.05πt, cos 0.05πt] and its first two derivatives."""
        w = 0.05 * math.pi
        s, c = math.sin(w * t), math.cos(w * t)
        return (np.array([s, c]), np.array([w * c, -w * s]), np.array([-w * w * s, -w * w * c]))

    @staticmethod
    def tau_det(t: float) -> Vec:
        """The deterministic part of the disturbance, eq. (51)."""
        return 0.25 * np.array([math.cos(0.1 * math.pi * t) * math.sin(0.5 * t),
                                0.5 * math.sin(0.15 * t) * math.sin(t / 3) * math.cos(0.02 * t)])


@dataclass(frozen=True)
class Vessel:
    """CyberShip II (Skjetne, Smogeli and Fossen 2004) in the earth-fixed frame.

    The dynamics are integrated in the body frame, M ν̇ + C(ν) ν + D(ν) ν = Rᵀ τ,
    with q̈ = R (ν̇ + S(r) ν): a derivation of its own, not the earth-fixed M*, C*.
    """

    m: float = 23.8
    Iz: float = 1.76
    xg: float = 0.046
    Xud: float = -2.0
    Yvd: float = -10.0
    Yrd: float = 0.0
    Nvd: float = 0.0
    Nrd: float = -1.0
    Xu: float = -0.72253
    Yv: float = -0.88965
    Yr: float = -7.250
    Nv: float = 0.03130
    Nr: float = -1.900
    Xuu: float = -1.32742
    Xuuu: float = -5.86643
    Yvv: float = -36.47287
    Yrv: float = -0.805
    Yvr: float = -0.845
    Yrr: float = -3.450
    Nvv: float = 3.95645
    Nrv: float = 0.130
    Nvr: float = 0.080
    Nrr: float = -0.750
    a: float = 2.0
    period: float = 60.0
    n: int = 3

    def body_mass(self) -> Vec:
        """M = M_RB + M_A."""
        return np.array([[self.m - self.Xud, 0.0, 0.0],
                         [0.0, self.m - self.Yvd, self.m * self.xg - self.Yrd],
                         [0.0, self.m * self.xg - self.Nvd, self.Iz - self.Nrd]])

    def acceleration(self, q: Vec, dq: Vec, force: Vec) -> Vec:
        """q̈ of the earth-fixed coordinates under the earth-fixed force."""
        c, s = math.cos(q[2]), math.sin(q[2])
        rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        nu = rot.T @ dq
        u, v, r = nu
        mm = self.body_mass()
        coriolis = np.array([[0.0, 0.0, -mm[1, 1] * v - mm[1, 2] * r],
                             [0.0, 0.0, mm[0, 0] * u],
                             [mm[1, 1] * v + mm[1, 2] * r, -mm[0, 0] * u, 0.0]])
        damping = -np.array([
            [self.Xu + self.Xuu * abs(u) + self.Xuuu * u * u, 0.0, 0.0],
            [0.0, self.Yv + self.Yvv * abs(v) + self.Yrv * abs(r), self.Yr + self.Yvr * abs(v) + self.Yrr * abs(r)],
            [0.0, self.Nv + self.Nvv * abs(v) + self.Nrv * abs(r), self.Nr + self.Nvr * abs(v) + self.Nrr * abs(r)]])
        dnu = np.linalg.solve(mm, rot.T @ force - coriolis @ nu - damping @ nu)
        skew = np.array([-r * v, r * u, 0.0])  # S(r) ν
        return rot @ (dnu + skew)

    def reference(self, t: float) -> tuple[Vec, Vec, Vec]:
        """The figure of eight x_d = -(a/2) sin 2ωt, y_d = -a sin ωt, ψ_d along the path."""
        a, w = self.a, 2 * math.pi / self.period
        x, y = -a / 2 * math.sin(2 * w * t), -a * math.sin(w * t)
        dx, dy = -a * w * math.cos(2 * w * t), -a * w * math.cos(w * t)
        ddx, ddy = 2 * a * w * w * math.sin(2 * w * t), a * w * w * math.sin(w * t)
        d3x, d3y = 4 * a * w**3 * math.cos(2 * w * t), a * w**3 * math.cos(w * t)
        den = dx * dx + dy * dy
        cross = dx * ddy - dy * ddx
        dpsi = cross / den
        ddpsi = ((dx * d3y - dy * d3x) * den - cross * 2 * (dx * ddx + dy * ddy)) / den**2
        return (np.array([x, y, math.atan2(dy, dx)]), np.array([dx, dy, dpsi]), np.array([ddx, ddy, ddpsi]))

    @staticmethod
    def tau_det(t: float) -> Vec:
        """A slowly turning mean environmental load [N, N, N·m]."""
        return np.array([0.1 * math.cos(0.1 * t), 0.1 * math.sin(0.08 * t), 0.02 * math.sin(0.05 * t)])
