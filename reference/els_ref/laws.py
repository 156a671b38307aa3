"""The five control laws of model spec §3-§4, each a function of (state of the
plant, reference, the law's own state) returning the command τ_c, the derivative of
the law's state and the signals the trace records."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

Vec = NDArray[np.float64]

NUSSBAUM = {
    "zeta2_cos": lambda z: z * z * math.cos(z),
    "zeta2_sin": lambda z: z * z * math.sin(z),
    "exp_cos": lambda z: math.exp(z * z) * math.cos(math.pi * z / 2),
}


@dataclass(frozen=True)
class Network:
    """ℓ Gaussian nodes with centres a_j [1, …, 1], a_j evenly spaced, eq. (13)."""

    ell: int
    width: float
    center_min: float
    center_max: float

    @cached_property
    def centres(self) -> Vec:
        """a_j, j = 1..ℓ, from center_min to center_max."""
        return np.linspace(self.center_min, self.center_max, self.ell)[:, None]

    def activations(self, x: Vec) -> Vec:
        """β(x) of one network."""
        d2 = ((x[None, :] - self.centres) ** 2).sum(axis=1)
        return np.exp(-d2 / self.width**2)


@dataclass(frozen=True)
class Signals:
    """What the trace records of a law beside the plant: χ (S for SMC), η, ς."""

    chi: Vec
    eta: float
    varsigma: float


@dataclass(frozen=True)
class Nussbaum:
    """Direct (30-33), indirect (41-44) and their variants without the output
    constraint (DAMWOOC, IAMWOOC). State: [ζ, Θ̂] (θ̂ for the indirect law)."""

    networks: int      # n for the direct law, 1 for the indirect
    constrained: bool  # the barrier ψ, ψ̆ or the plain δ
    k: float
    rho: float
    sigma: float
    kappa: Vec         # error bound κ = κ_c - κ_d
    delta: Vec
    net: Network
    nussbaum: str

    def command(self, q: Vec, dq: Vec, qd: Vec, dqd: Vec, state: Vec) -> tuple[Vec, Vec, Signals]:
        """τ_c and d[ζ, Θ̂]/dt."""
        zeta, theta = state
        e1, e2 = q - qd, dq - dqd
        if self.constrained:
            gap = self.kappa**2 - e1**2
            gain = self.delta / gap                                  # ψ, eq. (20)
            shaped = self.delta * (self.kappa**2 + e1**2) / gap**2   # ψ̆, eq. (23)
        else:
            gain = shaped = self.delta
        chi = e2 + gain * e1                                         # eq. (19)
        beta = self.net.activations(np.concatenate([q, dq]))
        beta_norm = math.sqrt(self.networks) * float(np.linalg.norm(beta))
        varsigma = beta_norm + float(np.linalg.norm(shaped * e2)) + 1.0
        eta = self.k + theta * varsigma**2
        chi2 = float(chi @ chi)
        tau_c = NUSSBAUM[self.nussbaum](zeta) * eta * chi
        rates = np.array([chi2 * eta, self.rho * chi2 * varsigma**2 - self.sigma * theta])
        return tau_c, rates, Signals(chi, eta, varsigma)


def sig(x: Vec, p: float) -> Vec:
    """sig(x)^p = |x|^p sgn(x), per component."""
    return np.abs(x) ** p * np.sign(x)


@dataclass(frozen=True)
class SlidingMode:
    """The terminal sliding-mode baseline, eq. (52-54) as read in model spec §4.
    State: Ŵ (ℓ × n) flattened row by row."""

    lam: float
    gamma: float
    A: float
    h: float
    Phi: float
    b_delta: float
    net: Network

    def command(self, q: Vec, dq: Vec, qd: Vec, dqd: Vec, state: Vec) -> tuple[Vec, Vec, Signals]:
        """τ_c and dŴ/dt."""
        n = q.size
        w = state.reshape(self.net.ell, n)
        e1, e2 = q - qd, dq - dqd
        s = e2 + self.lam * sig(e1, self.gamma)
        beta = self.net.activations(np.concatenate([q, dq]))
        s_norm = float(np.linalg.norm(s))
        switching = self.b_delta * s / s_norm if s_norm > 0 else np.zeros(n)
        tau_c = -self.A * sig(s, self.h) - w.T @ beta - switching
        return tau_c, (self.Phi * np.outer(beta, s)).ravel(), Signals(s, math.nan, math.nan)
