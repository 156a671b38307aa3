#!/usr/bin/env bash
# Reruns every command of docs/reproduction.md: tables into out/study/, figures
# into docs/figures/. Takes a few minutes on two cores.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --bin els
els=target/release/els
out=out/study
mkdir -p "$out" docs/figures
run() { local name=$1; shift; echo "== $name: els $*"; "$els" "$@" | tee "$out/$name.txt"; }

run paper-printed run --config scenarios/paper-printed.json --out "$out/paper-printed"
run paper-printed-no-noise run --config scenarios/paper-printed.json --no-noise --scheme direct --scheme indirect --out "$out/paper-printed-no-noise"
run paper-printed-dt convergence --config scenarios/paper-printed.json --scheme direct --scheme indirect --tf 1 --step 1e-4 --step 1e-5 --step 1e-6
run kappa-c run --config scenarios/kappa-c.json --out "$out/kappa-c"
run kappa-c-dt convergence --config scenarios/kappa-c.json --integrator rk4 --step 1e-3 --step 1e-4 --step 1e-5
run kappa-c-400s run --config scenarios/kappa-c.json --tf 400 --scheme direct --scheme indirect --scheme damwooc --scheme iamwooc --out "$out/kappa-c-400s"
run gentle-start run --config scenarios/gentle-start.json --out "$out/gentle-start"
run gentle-start-dt convergence --config scenarios/gentle-start.json --integrator rk4 --scheme direct --scheme indirect --step 1e-4 --step 1e-5 --step 1e-6
run gentle-start-40s run --config scenarios/gentle-start.json --tf 40 --scheme direct --scheme indirect --out "$out/gentle-start-40s"
run gentle-start-40s-rk4 run --config scenarios/gentle-start.json --tf 40 --integrator rk4 --dt 1e-4 --scheme direct --scheme indirect --out "$out/gentle-start-40s-dt1e-4"
run gentle-start-1s-dt convergence --config scenarios/gentle-start.json --integrator rk4 --scheme direct --scheme indirect --tf 1 --step 1e-5 --step 1e-6 --step 1e-7
run kappa-c-erf run --config docs/readings/kappa-c-erf.json --out "$out/kappa-c-erf"
run tight-bound run --config docs/readings/tight-bound.json --out "$out/tight-bound"
run kappa-c-no-noise run --config scenarios/kappa-c.json --no-noise --out "$out/kappa-c-no-noise"

"$els" figures --config scenarios/paper-printed.json --tf 0.3 --out-dt 1e-4 --out docs/figures/paper-printed-0.3s
run paper-printed-0.3s run --config scenarios/paper-printed.json --tf 0.3 --out-dt 1e-4 --scheme direct --scheme indirect --out "$out/paper-printed-0.3s"
"$els" figures --config scenarios/kappa-c.json --out docs/figures/kappa-c
"$els" figures --config scenarios/gentle-start.json --out docs/figures/gentle-start
"$els" figures --config scenarios/kappa-c.json --tf 400 --out docs/figures/kappa-c-400s
echo "study outputs in $out, figures in docs/figures"
