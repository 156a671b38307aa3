"""The closed loop with noise off (model spec §5): plant, actuator and law as one
ODE. The four Nussbaum-gain laws are integrated by scipy's Radau at tight
tolerances; the sliding-mode law, discontinuous, by forward Euler at a fixed step.
Classic RK4 at a fixed step is there for paper-printed's stop times, which no
adaptive solver reaches (both give up within the first millisecond)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.integrate import solve_ivp

from .laws import NUSSBAUM, Nussbaum, SlidingMode
from .metrics import Metrics, from_quadrature, from_steps
from .scenario import Scenario

Vec = NDArray[np.float64]


class Stopped(Exception):
    """The run cannot go on from time t: a value turned non-finite (`diverged`) or
    the solver used up its budget of right-hand-side evaluations (`budget`)."""

    def __init__(self, status: str, t: float, message: str) -> None:
        super().__init__(message)
        self.status = status
        self.t = t


@dataclass
class Run:
    """One scheme's run: the trace on the output grid (columns named as `els run`
    writes them) and the metrics."""

    columns: list[str]
    trace: NDArray[np.float64]
    metrics: Metrics


def column_names(n: int) -> list[str]:
    """The trace columns of `els run`, one per degree of freedom of each signal."""
    per = ["q", "qd", "e1_", "e2_", "chi", "tau_c", "tau", "taud"]
    cols = ["t"]
    for name in per:
        cols += [f"{name}{i + 1}" for i in range(n)]
    return cols + ["theta_hat", "zeta", "n_zeta", "eta", "varsigma"]


class Loop:
    """The right-hand side of one scheme's closed loop and its trace row."""

    def __init__(self, scenario: Scenario, scheme: str) -> None:
        self.plant = scenario.plant()
        self.n = self.plant.n
        self.law: Nussbaum | SlidingMode = scenario.law(scheme)
        self.saturate = scenario.actuator()
        self.deterministic = bool(scenario.tree["disturbance"]["deterministic"])
        self.q0 = scenario.vec("task", "q0")
        self.dq0 = scenario.vec("task", "dq0")
        self.kappa = scenario.kappa()
        self.constrained = isinstance(self.law, Nussbaum) and self.law.constrained
        if isinstance(self.law, Nussbaum):
            self.law_state0 = np.array([scenario.tree["nussbaum"]["zeta0"], scenario.theta0(scheme)])
        else:
            self.law_state0 = np.zeros(self.law.net.ell * self.n)
        if self.q0.size != self.n:
            raise ValueError(f"task.q0 has {self.q0.size} values; the plant has {self.n} degrees of freedom")
        e0 = np.abs(self.q0 - self.plant.reference(0.0)[0])
        if self.constrained and np.any(e0 >= self.kappa):
            i = int(np.argmax(e0 - self.kappa))
            raise ValueError(f"|e1,{i + 1}(0)| = {e0[i]} is not below its bound κ = {self.kappa[i]} "
                             "(Assumption 3): a constrained scheme cannot start there")

    def evaluate(self, t: float, x: Vec) -> tuple[Vec, Vec, Vec, Vec, Vec, Vec]:
        """From the loop state [q, q̇, law state]: its derivative, τ_c, τ, τ_d, the
        reference q_d and the law's recorded signals (χ, η, ς)."""
        n = self.n
        q, dq, z = x[:n], x[n:2 * n], x[2 * n:]
        qd, dqd, ddqd = self.plant.reference(t)
        tau_c, dz, sig = self.law.command(q, dq, qd, dqd, z)
        tau = self.saturate(tau_c)
        taud = self.plant.tau_det(t) if self.deterministic else np.zeros(n)
        ddq = self.plant.acceleration(q, dq, tau + taud)
        dx = np.concatenate([dq, ddq, dz])
        if not math.isfinite(float(dx.sum()) + float(tau_c.sum())):  # inf - inf is NaN: still caught
            raise Stopped("diverged", t, f"a value turned non-finite at t = {t}")
        return dx, tau_c, tau, taud, qd, np.array([*sig.chi, sig.eta, sig.varsigma])

    def row(self, t: float, x: Vec) -> Vec:
        """One trace row at (t, x)."""
        n = self.n
        _, tau_c, tau, taud, qd, sig = self.evaluate(t, x)
        q, dq = x[:n], x[n:2 * n]
        dqd = self.plant.reference(t)[1]
        z = x[2 * n:]
        if isinstance(self.law, Nussbaum):
            zeta, theta = z
            tail = [theta, zeta, NUSSBAUM[self.law.nussbaum](zeta), sig[n], sig[n + 1]]
        else:
            tail = [float(np.linalg.norm(z)), math.nan, math.nan, math.nan, math.nan]
        return np.array([t, *q, *qd, *(q - qd), *(dq - dqd), *sig[:n], *tau_c, *tau, *taud, *tail])


def output_grid(t_end: float, out_dt: float) -> Vec:
    """The output times k·out_dt up to t_end."""
    count = int(math.floor(t_end / out_dt + 1e-9))
    return np.arange(count + 1) * out_dt


def simulate_nussbaum(scenario: Scenario, scheme: str, rtol: float, atol: float,
                      max_evals: int) -> Run:
    """A Nussbaum-gain scheme by Radau. IAE and ∫|τ| are carried as extra states, so
    they are the integrals to the solver's tolerance, which the trapezoid rule over
    the Rust's steps approximates to O(h²). A run that needs more than max_evals
    evaluations of the right-hand side stops with status `budget`."""
    loop = Loop(scenario, scheme)
    n = loop.n
    evals = 0

    def rhs(t: float, y: Vec) -> Vec:
        nonlocal evals
        evals += 1
        if evals > max_evals:
            raise Stopped("budget", t, f"Radau needed more than {max_evals} evaluations by t = {t}")
        x = y[:-2 * n]
        dx, _, tau, _, qd, _ = loop.evaluate(t, x)
        return np.concatenate([dx, np.abs(x[:n] - qd), np.abs(tau)])

    events = []
    if loop.constrained:
        for i in range(n):
            def barrier(t: float, y: Vec, i: int = i) -> float:
                return loop.kappa[i] - abs(y[i] - loop.plant.reference(t)[0][i])
            barrier.terminal = True  # type: ignore[attr-defined]
            events.append(barrier)
    y0 = np.concatenate([loop.q0, loop.dq0, loop.law_state0, np.zeros(2 * n)])
    status, message = "ok", "ran to the horizon"
    try:
        sol = solve_ivp(rhs, (0.0, scenario.t_f), y0, method="Radau", rtol=rtol, atol=atol,
                        dense_output=True, events=events or None)
    except Stopped as stop:
        nan = [math.nan] * n
        return Run(column_names(n), np.empty((0, len(column_names(n)))),
                   Metrics(stop.status, stop.t, nan, nan, nan, str(stop)))
    if sol.status == 1:
        joint = next(i for i, te in enumerate(sol.t_events) if te.size)
        status, message = "barrier", f"|e1,{joint + 1}| reached κ_{joint + 1}"
    elif sol.status == -1:
        status, message = "failed", sol.message
    t_end = float(sol.t[-1])
    grid = output_grid(t_end, scenario.out_dt)
    trace = np.array([loop.row(t, sol.sol(t)[:-2 * n]) for t in grid])
    qd_steps = np.array([loop.plant.reference(t)[0] for t in sol.t])
    e_steps = np.abs(sol.y[:n].T - qd_steps)
    max_e = np.maximum(e_steps.max(axis=0), np.abs(trace[:, 1 + 2 * n:1 + 3 * n]).max(axis=0))
    yf = sol.y[:, -1]
    metrics = from_quadrature(t_end, yf[-2 * n:-n], yf[-n:], max_e, status, message)
    return Run(column_names(n), trace, metrics)


def simulate_fixed(scenario: Scenario, scheme: str, step: float, method: str) -> Run:
    """A run at a fixed step: forward Euler ("euler") or classic RK4 ("rk4"). The law
    is evaluated inside each stage, so under Euler it is evaluated at each step's
    start and held over it, with u_δ = b_δ S/‖S‖ as written. A constrained scheme
    stops at the start of the step in which |e1,i| reaches κ_i at its end or in any
    of its stages; that step is discarded. Metrics by the trapezoid rule over the
    step points."""
    loop = Loop(scenario, scheme)
    n = loop.n
    steps = int(round(scenario.t_f / step))
    every = int(round(scenario.out_dt / step))
    if abs(steps * step - scenario.t_f) > 1e-9 * scenario.t_f or abs(every * step - scenario.out_dt) > 1e-12:
        raise ValueError(f"the step {step} must divide t_f = {scenario.t_f} and out_dt = {scenario.out_dt}")

    def admissible(t: float, x: Vec) -> bool:
        return not loop.constrained or bool(np.all(np.abs(x[:n] - loop.plant.reference(t)[0]) < loop.kappa))

    x = np.concatenate([loop.q0, loop.dq0, loop.law_state0])
    t_pts = np.empty(steps + 1)
    abs_e = np.empty((steps + 1, n))
    abs_tau = np.empty((steps + 1, n))
    rows = []
    status, message, recorded = "ok", "ran to the horizon", 0
    for k in range(steps + 1):
        t = k * step
        try:
            dx, _, tau, _, qd, _ = loop.evaluate(t, x)
            t_pts[k], abs_e[k], abs_tau[k] = t, np.abs(x[:n] - qd), np.abs(tau)
            recorded = k + 1
            if k % every == 0:
                rows.append(loop.row(t, x))
            if k == steps:
                break
            if method == "euler":
                x_next = x + step * dx
            else:
                x2 = x + step / 2 * dx
                if not admissible(t + step / 2, x2):
                    raise Stopped("barrier", t, "|e1| reached κ in a stage")
                d2 = loop.evaluate(t + step / 2, x2)[0]
                x3 = x + step / 2 * d2
                if not admissible(t + step / 2, x3):
                    raise Stopped("barrier", t, "|e1| reached κ in a stage")
                d3 = loop.evaluate(t + step / 2, x3)[0]
                x4 = x + step * d3
                if not admissible(t + step, x4):
                    raise Stopped("barrier", t, "|e1| reached κ in a stage")
                d4 = loop.evaluate(t + step, x4)[0]
                x_next = x + step / 6 * (dx + 2 * d2 + 2 * d3 + d4)
            if not admissible(t + step, x_next):
                raise Stopped("barrier", t, "|e1| reached κ at the end of a step")
            x = x_next
        except Stopped as stop:
            status, message = stop.status, str(stop)
            break
    sl = slice(0, recorded)
    metrics = from_steps(t_pts[sl], abs_e[sl], abs_tau[sl], status, message)
    return Run(column_names(n), np.array(rows), metrics)


def simulate(scenario: Scenario, scheme: str, rtol: float = 1e-9, atol: float = 1e-9,
             smc_step: float = 2.5e-5, max_evals: int = 2_000_000) -> Run:
    """One scheme's run: Radau for the Nussbaum-gain laws, Euler for SMC."""
    if scheme == "smc":
        return simulate_fixed(scenario, scheme, smc_step, "euler")
    return simulate_nussbaum(scenario, scheme, rtol, atol, max_evals)
