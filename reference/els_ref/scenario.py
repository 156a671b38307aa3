"""Scenarios: a preset's JSON merged over the defaults of the plant it names
(model spec §1-§4 for the arm, docs/model-readings.md for the vessel)."""

from __future__ import annotations

import copy
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np

from .laws import NUSSBAUM, Network, Nussbaum, SlidingMode
from .plant import TwoLinkArm, Vessel

SCHEMES = ("direct", "indirect", "smc", "damwooc", "iamwooc")

ARM_DEFAULTS: dict[str, Any] = {
    "plant": {"model": "two_link_arm"},
    "actuator": {"tau_m": [25.0, 25.0], "model": "saturation"},
    "disturbance": {"deterministic": True, "v": [1.2, 1.0]},
    "task": {"q0": [0.2, 1.1], "dq0": [0.0, 0.0], "kappa_c": [1.22, 1.22], "kappa_d": [1.0, 1.0],
             "delta": [0.3, 0.3]},
    "network": {"ell": 20, "width": 2.0, "center_min": -2.0, "center_max": 2.0},
    "nussbaum": {"function": "zeta2_cos", "zeta0": 0.1},
    "direct": {"k": 16.0, "rho": 2.0, "sigma": 0.01, "theta0": 0.0},
    "indirect": {"k1": 16.0, "rho_bar": 2.0, "sigma_bar": 0.01, "theta0": 0.0},
    "smc": {"lambda": 5.0, "gamma": 0.6, "A": 20.0, "h": 0.7, "Phi": 10.0, "b_delta": 2.0},
    "sim": {"dt": 1e-4, "t_f": 40.0, "out_dt": 0.01},
}

VESSEL_DEFAULTS: dict[str, Any] = copy.deepcopy(ARM_DEFAULTS) | {
    "plant": {"model": "vessel"},
    "actuator": {"tau_m": [2.0, 2.0, 1.5], "model": "saturation"},
    "disturbance": {"deterministic": True, "v": [0.1, 0.1, 0.02]},
    "task": {"q0": [0.0, 0.0, 0.0], "dq0": [0.0, 0.0, 0.0], "kappa_c": [1.5, 2.5, 3.0],
             "kappa_d": [1.0, 2.0, 3 * math.pi / 4], "delta": [0.3, 0.3, 0.3]},
    "sim": {"dt": 1e-4, "t_f": 60.0, "out_dt": 0.01},
}


def merge(base: dict[str, Any], given: dict[str, Any]) -> dict[str, Any]:
    """The base with every field the given tree names replaced."""
    out = copy.deepcopy(base)
    for key, value in given.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merge(out[key], value)
        else:
            out[key] = value
    return out


@dataclass(frozen=True)
class Scenario:
    """What one run needs: the plant, the task, the five laws' gains, the horizon."""

    tree: dict[str, Any]

    @staticmethod
    def load(path: Path, noise_off: bool) -> "Scenario":
        """Reads a preset. Noise is not modelled here: refused unless switched off."""
        given = json.loads(path.read_text())
        model = given.get("plant", {}).get("model", "two_link_arm")
        if model not in ("two_link_arm", "vessel"):
            raise ValueError(f"{path}: plant.model '{model}' is not two_link_arm or vessel")
        tree = merge(ARM_DEFAULTS if model == "two_link_arm" else VESSEL_DEFAULTS, given)
        if noise_off:
            tree["disturbance"]["v"] = [0.0] * len(tree["disturbance"]["v"])
        elif any(v != 0 for v in tree["disturbance"]["v"]):
            raise ValueError(f"{path}: disturbance.v = {tree['disturbance']['v']}: the reference simulator "
                             "has no noise model (runs with noise on agree only statistically); switch it off")
        digital = given.get("digital", {})
        if digital.get("ts", 0) != 0:
            raise ValueError(f"{path}: digital.ts = {digital['ts']}: the reference simulates continuous time only")
        return Scenario(tree)

    def with_horizon(self, t_f: float) -> "Scenario":
        """The same scenario over another horizon."""
        return Scenario(merge(self.tree, {"sim": {"t_f": t_f}}))

    @property
    def t_f(self) -> float:
        return float(self.tree["sim"]["t_f"])

    @property
    def out_dt(self) -> float:
        return float(self.tree["sim"]["out_dt"])

    def plant(self) -> TwoLinkArm | Vessel:
        p = {k: v for k, v in self.tree["plant"].items() if k != "model"}
        if self.tree["plant"]["model"] == "two_link_arm":
            p.pop("L2", None)  # draws the arm only
            return TwoLinkArm(**p)
        fields = Vessel.__dataclass_fields__
        unknown = [k for k in p if k not in fields]
        if unknown:
            raise ValueError(f"plant.{unknown[0]}: the reference's vessel has no such parameter")
        return Vessel(**p)

    def vec(self, group: str, field: str) -> np.ndarray:
        return np.array(self.tree[group][field], dtype=float)

    def kappa(self) -> np.ndarray:
        """The error bound κ = κ_c - κ_d, eq. (21)."""
        return self.vec("task", "kappa_c") - self.vec("task", "kappa_d")

    def actuator(self) -> Callable[[np.ndarray], np.ndarray]:
        """τ = sat(τ_c), eq. (2), or the smooth model (3)."""
        tau_m = self.vec("actuator", "tau_m")
        if self.tree["actuator"]["model"] == "erf":
            from scipy.special import erf
            return lambda tc: tau_m * erf(math.sqrt(math.pi) * tc / (2 * tau_m))
        return lambda tc: np.clip(tc, -tau_m, tau_m)

    def law(self, scheme: str) -> Nussbaum | SlidingMode:
        """The scheme's law with this scenario's gains."""
        net = Network(**self.tree["network"])
        if self.tree["nussbaum"]["function"] not in NUSSBAUM:
            raise ValueError(f"nussbaum.function '{self.tree['nussbaum']['function']}' is not one of "
                             f"{', '.join(NUSSBAUM)}")
        if scheme == "smc":
            s = self.tree["smc"]
            return SlidingMode(s["lambda"], s["gamma"], s["A"], s["h"], s["Phi"], s["b_delta"], net)
        common = dict(kappa=self.kappa(), delta=self.vec("task", "delta"), net=net,
                      nussbaum=self.tree["nussbaum"]["function"])
        d, i = self.tree["direct"], self.tree["indirect"]
        n = len(self.tree["task"]["q0"])
        if scheme in ("direct", "damwooc"):
            return Nussbaum(n, scheme == "direct", d["k"], d["rho"], d["sigma"], **common)
        if scheme in ("indirect", "iamwooc"):
            return Nussbaum(1, scheme == "indirect", i["k1"], i["rho_bar"], i["sigma_bar"], **common)
        raise ValueError(f"unknown scheme '{scheme}'; the schemes are {', '.join(SCHEMES)}")

    def theta0(self, scheme: str) -> float:
        return float(self.tree["direct" if scheme in ("direct", "damwooc") else "indirect"]["theta0"])
