"""Runs the Rust CLI `els` and the reference simulator on the same presets with
noise off and compares them: metrics, status, stop time and the traces.

    python3 reference/compare.py                  # the full comparison, printed
    python3 reference/compare.py --doc            # ... and written into docs/reproduction.md
    python3 reference/compare.py --check --tf 2   # the test: fails when the two disagree

Run it with the venv's Python (reference/.venv/bin/python, made by scripts/setup.sh);
`els` is target/release/els (or $ELS).
"""

from __future__ import annotations

import argparse
import csv
import datetime
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from els_ref.loop import Run, simulate, simulate_fixed  # noqa: E402
from els_ref.scenario import SCHEMES, Scenario  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
PRESETS = ("kappa-c", "gentle-start", "vessel-figure-eight")
RTOL = ATOL = 1e-9
PP_BUDGET = 20_000  # Radau evaluations for a paper-printed run (it gives up within 0.3 ms)
SMC_STEP = 2.5e-5  # the Rust's current SMC step under `auto` (dt / 40 at dt = 1 ms)
BEGIN = "<!-- reference comparison: begin (written by reference/compare.py --doc) -->"
END = "<!-- reference comparison: end -->"
# --check: the largest relative difference of IAE, MIAC and max |e1| allowed, per
# kind of run, and the largest trace difference as a share of a signal's range.
TOLERANCE = {"smooth": 1e-3, "smc": 1e-6}
TRACE_TOLERANCE = {"smooth": 5e-3, "smc": 1e-6}


@dataclass
class Side:
    """One implementation's run of one scheme: status, stop time, metrics, trace."""

    status: str
    t_end: float
    iae: list[float]
    miac: list[float]
    max_e: list[float]
    trace: dict[str, np.ndarray]


def els_binary() -> Path:
    path = Path(os.environ.get("ELS", ROOT / "target" / "release" / "els"))
    if not path.is_file():
        sys.exit(f"compare.py: {path} does not exist: build it with `cargo build --release` (or set ELS)")
    return path


def run_rust(preset: Path, out: Path, tf: float | None, extra: list[str]) -> dict[str, Side]:
    """`els run --no-noise` of a preset; every scheme it wrote, read back."""
    cmd = [str(els_binary()), "run", "--config", str(preset), "--no-noise", "--out", str(out), *extra]
    if tf is not None:
        cmd += ["--tf", repr(tf)]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"compare.py: {' '.join(cmd)} failed: {done.stderr.strip()}")
    metrics = json.loads((out / "metrics.json").read_text())
    sides = {}
    for scheme, m in metrics.items():
        with open(out / f"{scheme}.csv") as f:
            rows = list(csv.reader(f))
        cols = rows[0]
        data = np.array([[float(v) if v != "" else math.nan for v in r] for r in rows[1:]])
        sides[scheme] = Side(m["status"], m["t_end"], m["iae"], m["miac"], m["max_abs_e"],
                             {c: data[:, j] for j, c in enumerate(cols)})
    return sides


def from_python(run: Run) -> Side:
    m = run.metrics
    trace = {c: run.trace[:, j] for j, c in enumerate(run.columns)} if run.trace.size else {}
    return Side(m.status, m.t_end, m.iae, m.miac, m.max_abs_e, trace)


def rel(a: float, b: float) -> float:
    """|a - b| relative to |a| (0 when both are 0)."""
    if a == b:
        return 0.0
    return abs(a - b) / max(abs(a), 1e-300)


def metric_diff(r: Side, p: Side) -> float:
    """The largest relative difference over IAE, MIAC and max |e1| of every DOF."""
    pairs = zip(r.iae + r.miac + r.max_e, p.iae + p.miac + p.max_e)
    return max(rel(a, b) for a, b in pairs)


def trace_diff(r: Side, p: Side) -> tuple[float, str]:
    """The largest |Rust - Python| over the common output points, as a share of the
    Rust signal's range over the horizon, and the column where it is."""
    if not p.trace or not r.trace:
        return math.nan, "-"
    n = min(len(r.trace["t"]), len(p.trace["t"]))
    if n == 0 or np.max(np.abs(r.trace["t"][:n] - p.trace["t"][:n])) > 1e-9:
        return math.nan, "grids differ"
    worst, where = 0.0, "-"
    for col, rv in r.trace.items():
        if col == "t" or col not in p.trace or np.all(np.isnan(rv)):
            continue
        span = float(np.nanmax(rv) - np.nanmin(rv))
        if span == 0:
            continue
        share = float(np.nanmax(np.abs(rv[:n] - p.trace[col][:n]))) / span
        if share > worst:
            worst, where = share, col
    return worst, where


def fmt(x: float) -> str:
    return f"{x:.5g}"


def joined(values: list[float]) -> str:
    return " / ".join(fmt(v) for v in values)


def status_of(s: Side) -> str:
    return s.status if s.status != "ok" else f"ok {fmt(s.t_end)} s"


def table_rows(preset: str, rows: list[tuple[str, Side, Side]]) -> list[str]:
    lines = [f"**{preset}**", "",
             "| scheme (Rust run) | status: Rust · Python | IAE per DOF: Rust · Python | "
             "MIAC per DOF: Rust · Python | max \\|e1\\| per DOF: Rust · Python | largest relative "
             "difference (IAE, MIAC, max \\|e1\\|) | largest trace difference / range (column) |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for label, r, p in rows:
        share, col = trace_diff(r, p)
        lines.append(f"| {label} | {status_of(r)} · {status_of(p)} | {joined(r.iae)} · {joined(p.iae)} | "
                     f"{joined(r.miac)} · {joined(p.miac)} | {joined(r.max_e)} · {joined(p.max_e)} | "
                     f"{metric_diff(r, p):.1e} | {share:.1e} ({col}) |")
    return lines + [""]


def compare_preset(name: str, tf: float | None, smc_tf: float | None, schemes: list[str],
                   work: Path) -> list[tuple[str, str, Side, Side]]:
    """(kind, label, Rust, Python) per compared row of one preset."""
    path = ROOT / "scenarios" / f"{name}.json"
    scenario = Scenario.load(path, noise_off=True)
    if tf is not None:
        scenario = scenario.with_horizon(tf)
    smc_horizon = min(scenario.t_f, smc_tf) if smc_tf is not None else scenario.t_f
    rows = []
    for scheme in schemes:
        started = time.time()
        if scheme == "smc":
            py = from_python(simulate(scenario.with_horizon(smc_horizon), scheme, RTOL, ATOL, SMC_STEP))
            euler = run_rust(path, work / name / "euler", smc_horizon,
                             ["--scheme", "smc", "--integrator", "euler", "--dt", repr(SMC_STEP)])["smc"]
            auto = run_rust(path, work / name / "smc-auto", smc_horizon, ["--scheme", "smc"])["smc"]
            rows.append(("smc", "SMC (Rust euler, 25 µs)", euler, py))
            rows.append(("info", "SMC (Rust auto: informative)", auto, py))
        else:
            py = from_python(simulate(scenario, scheme, RTOL, ATOL, SMC_STEP))
            rust = run_rust(path, work / name / scheme, scenario.t_f, ["--scheme", scheme])[scheme]
            rows.append(("smooth", scheme, rust, py))
        print(f"  {name} {scheme}: Python {time.time() - started:.1f} s", file=sys.stderr)
    return rows


def paper_printed(work: Path) -> list[str]:
    """The chaotic stop times of paper-printed's direct and indirect laws, noise off,
    1 s: Rust RK4 over four steps and ROS2 beside Python's RK4 over two steps and
    Radau at two tolerances."""
    path = ROOT / "scenarios" / "paper-printed.json"
    scenario = Scenario.load(path, noise_off=True).with_horizon(1.0)
    lines = ["**paper-printed** (direct and indirect, noise off, 1 s: the stop is chaotic, so the stop "
             "times are compared as a spread)", "",
             "| run | direct: status, stop [s] | indirect: status, stop [s] |", "| --- | --- | --- |"]
    stops: dict[str, list[float]] = {"rust": [], "python": []}
    for dt in ("1e-3", "1e-4", "1e-5", "1e-6"):
        r = run_rust(path, work / f"pp-rk4-{dt}", 1.0,
                     ["--scheme", "direct", "--scheme", "indirect", "--integrator", "rk4", "--dt", dt])
        lines.append(f"| Rust RK4, dt = {dt} | {r['direct'].status}, {fmt(r['direct'].t_end)} | "
                     f"{r['indirect'].status}, {fmt(r['indirect'].t_end)} |")
        stops["rust"] += [r["direct"].t_end, r["indirect"].t_end]
    r = run_rust(path, work / "pp-ros2", 1.0, ["--scheme", "direct", "--scheme", "indirect", "--integrator", "ros2"])
    lines.append(f"| Rust ROS2, steps ≤ 1e-4 s, rtol 1e-5, atol 1e-7 | {r['direct'].status}, {fmt(r['direct'].t_end)} | "
                 f"{r['indirect'].status}, {fmt(r['indirect'].t_end)} |")
    for dt in (1e-3, 1e-4):
        runs = {s: simulate_fixed(scenario, s, dt, "rk4").metrics for s in ("direct", "indirect")}
        lines.append(f"| Python RK4, dt = {dt:.0e} | {runs['direct'].status}, {fmt(runs['direct'].t_end)} | "
                     f"{runs['indirect'].status}, {fmt(runs['indirect'].t_end)} |")
        stops["python"] += [m.t_end for m in runs.values() if m.status == "barrier"]
    for tol in (1e-6, 1e-8):
        runs = {s: simulate(scenario, s, tol, tol, max_evals=PP_BUDGET).metrics for s in ("direct", "indirect")}
        lines.append(f"| Python Radau, rtol = atol = {tol:.0e} (at most {PP_BUDGET:,} evaluations) | "
                     f"{runs['direct'].status}, {fmt(runs['direct'].t_end)} | "
                     f"{runs['indirect'].status}, {fmt(runs['indirect'].t_end)} |")
    rust = stops["rust"]
    py = stops["python"]
    inside = sum(min(rust) <= t <= max(rust) for t in py)
    lines += ["", f"Barrier stops: Rust RK4 {fmt(min(rust))}-{fmt(max(rust))} s over its four steps; "
              f"{inside} of the {len(py)} Python RK4 stops lie inside that range"
              + (f" ({fmt(min(py))}-{fmt(max(py))} s)" if py else "")
              + ". Both adaptive solvers give up within the first millisecond.", ""]
    return lines


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--tf", type=float, help="horizon for every preset (default: each preset's own)")
    ap.add_argument("--smc-tf", type=float,
                    help="a shorter horizon for SMC, whose Euler steps of 25 µs are slow in Python")
    ap.add_argument("--presets", nargs="+", default=list(PRESETS), choices=PRESETS)
    ap.add_argument("--schemes", nargs="+", default=list(SCHEMES), choices=SCHEMES)
    ap.add_argument("--check", action="store_true",
                    help="exit 1 when a row differs beyond the tolerances (see TOLERANCE in this file)")
    ap.add_argument("--doc", action="store_true", help="write the table into docs/reproduction.md")
    ap.add_argument("--no-paper-printed", action="store_true", help="leave out paper-printed's stop times")
    args = ap.parse_args()
    for flag, value in (("--tf", args.tf), ("--smc-tf", args.smc_tf)):
        if value is not None and not (value > 0 and math.isfinite(value)):
            sys.exit(f"compare.py: {flag} {value}: the horizon must be a positive number of seconds")
    started = time.time()
    lines: list[str] = []
    failures: list[str] = []
    with tempfile.TemporaryDirectory(prefix="els-compare-") as tmp:
        for name in args.presets:
            try:
                rows = compare_preset(name, args.tf, args.smc_tf, args.schemes, Path(tmp))
            except ValueError as e:  # a scenario the reference refuses, named by its field
                sys.exit(f"compare.py: {name}: {e}")
            lines += table_rows(name, [(label, r, p) for _, label, r, p in rows])
            for kind, label, r, p in rows:
                if kind == "info":
                    continue
                diff = metric_diff(r, p)
                share, col = trace_diff(r, p)
                if r.status != p.status or rel(r.t_end, p.t_end) > TOLERANCE[kind]:
                    failures.append(f"{name} {label}: status {status_of(r)} against {status_of(p)}")
                if not diff <= TOLERANCE[kind]:
                    failures.append(f"{name} {label}: metrics differ by {diff:.2e} (tolerance {TOLERANCE[kind]})")
                if not share <= TRACE_TOLERANCE[kind]:
                    failures.append(f"{name} {label}: trace column {col} differs by {share:.2e} of its range "
                                    f"(tolerance {TRACE_TOLERANCE[kind]})")
        if not args.no_paper_printed and not args.check:
            lines += paper_printed(Path(tmp))
    took = time.time() - started
    horizon = f"{args.tf:g} s" if args.tf is not None else "each preset's own (40 s, 10 s, 60 s)"
    if args.smc_tf is not None:
        horizon += (f", SMC at most {args.smc_tf:g} s (forward Euler at 25 µs costs the Python loop "
                    "about 0.1-0.2 ms a step, so a 60-s SMC run would take over an hour on a busy core)")
    command = "reference/.venv/bin/python " + " ".join(["reference/compare.py", *sys.argv[1:]])
    head = [f"Generated {datetime.date.today().isoformat()} by `{command}` in {took / 60:.1f} minutes: "
            f"noise off, horizon {horizon}. Rust: the preset as shipped (`els run --config P --no-noise`; "
            f"SMC also with `--integrator euler --dt 2.5e-5`). Python (`reference/`): Radau at "
            f"rtol = atol = {RTOL:g} for the four Nussbaum-gain laws, IAE and ∫\\|τ\\| carried as states "
            f"of the ODE; SMC by forward Euler at {SMC_STEP:g} s, metrics by the trapezoid rule over its "
            "steps. Relative differences are taken to the Rust value; a trace difference is the largest "
            "over the 10-ms output points as a share of that signal's range in the Rust run.", ""]
    block = "\n".join(head + lines).rstrip() + "\n"
    print(block)
    if args.doc:
        doc = ROOT / "docs" / "reproduction.md"
        text = doc.read_text()
        if BEGIN not in text or END not in text:
            sys.exit(f"compare.py: {doc} has no block between '{BEGIN}' and '{END}'")
        before, rest = text.split(BEGIN, 1)
        after = rest.split(END, 1)[1]
        doc.write_text(f"{before}{BEGIN}\n{block}{END}{after}")
        print(f"wrote the table into {doc}", file=sys.stderr)
    if args.check:
        if failures:
            print("the Rust and the Python runs disagree:\n  " + "\n  ".join(failures), file=sys.stderr)
            sys.exit(1)
        print("the Rust and the Python runs agree within the tolerances", file=sys.stderr)


if __name__ == "__main__":
    main()
