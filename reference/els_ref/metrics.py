"""The metrics of model spec §6 that the comparison reads: IAE, MIAC, max |e1|,
status and stop time."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray


@dataclass(frozen=True)
class Metrics:
    """Per degree of freedom IAE_i = ∫|e1,i| dt and MIAC_i = (1/t_end) ∫|τ_i| dt over
    [0, t_end], and max |e1,i|; with the run's status and its end."""

    status: str          # ok, barrier, diverged, budget or failed (the solver gave up)
    t_end: float
    iae: list[float]
    miac: list[float]
    max_abs_e: list[float]
    message: str


def trapezoid(t: NDArray[np.float64], values: NDArray[np.float64]) -> NDArray[np.float64]:
    """∫ values dt by the trapezoid rule over the points t (values: one row per point)."""
    dt = np.diff(t)[:, None]
    return (dt * (values[1:] + values[:-1]) / 2).sum(axis=0)


def from_steps(t: NDArray[np.float64], abs_e: NDArray[np.float64], abs_tau: NDArray[np.float64],
               status: str, message: str) -> Metrics:
    """The metrics by the trapezoid rule over a fixed-step integrator's step points."""
    t_end = float(t[-1])
    return Metrics(status, t_end, trapezoid(t, abs_e).tolist(),
                   (trapezoid(t, abs_tau) / t_end).tolist(), abs_e.max(axis=0).tolist(), message)


def from_quadrature(t_end: float, iae: NDArray[np.float64], int_abs_tau: NDArray[np.float64],
                    max_abs_e: NDArray[np.float64], status: str, message: str) -> Metrics:
    """The metrics from integrals carried as states of the ODE (solved to its tolerance)."""
    return Metrics(status, t_end, iae.tolist(), (int_abs_tau / t_end).tolist(), max_abs_e.tolist(), message)
