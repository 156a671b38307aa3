#!/usr/bin/env bash
# Reruns every command of docs/reproduction.md: the printed tables go to
# out/study/<name>.txt (with the traces and metrics beside them), the figures to
# docs/figures/. 11.6 minutes of CPU time: about six minutes on two idle cores.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --bin els
els=${CARGO_TARGET_DIR:-target}/release/els
out=out/study
mkdir -p "$out" docs/figures
run() { local name=$1; shift; echo "== $name: els $*"; "$els" "$@" | tee "$out/$name.txt"; }
# Prints an awk program's result over a trace, as the study quotes it.
calc() { local name=$1; shift; echo "== $name: awk $*"; awk "$@" | tee "$out/$name.txt"; }

# t = 0: every term of each law, for every preset.
for preset in paper-printed kappa-c gentle-start; do
  run "initial-$preset" initial --config "scenarios/$preset.json"
done

# 1. paper-printed: the runs, noise off, 20 seeds, and the stop time over steps × seeds.
run paper-printed run --config scenarios/paper-printed.json --out "$out/paper-printed"
run paper-printed-no-noise run --config scenarios/paper-printed.json --no-noise --out "$out/paper-printed-no-noise"
run paper-printed-seeds ensemble --config scenarios/paper-printed.json --seeds 20 --out "$out/paper-printed-seeds"
for dt in 1e-3 1e-4 1e-5 1e-6; do
  run "stops-rk4-$dt" ensemble --config scenarios/paper-printed.json --tf 1 --dt "$dt" --seeds 20 \
    --scheme direct --scheme indirect --out "$out/stops-rk4-$dt"
  run "stops-rk4-$dt-no-noise" run --config scenarios/paper-printed.json --tf 1 --dt "$dt" --no-noise \
    --scheme direct --scheme indirect --out "$out/stops-rk4-$dt-no-noise"
done
run stops-ros2 ensemble --config scenarios/paper-printed.json --tf 1 --integrator ros2 --dt 1e-3 --seeds 20 \
  --scheme direct --scheme indirect --out "$out/stops-ros2"
run stops-ros2-no-noise run --config scenarios/paper-printed.json --tf 1 --integrator ros2 --dt 1e-3 --no-noise \
  --scheme direct --scheme indirect --out "$out/stops-ros2-no-noise"
# One ulp of q1(0): the last bit of rounding moves the stop.
run stops-ulp run --config docs/readings/paper-printed-ulp.json --tf 1 --scheme direct --scheme indirect --out "$out/stops-ulp"
run stops-ulp-q2 run --config docs/readings/paper-printed-ulp-q2.json --tf 1 --scheme direct --scheme indirect --out "$out/stops-ulp-q2"
run stops-rk4-1e-4-seed1 run --config scenarios/paper-printed.json --tf 1 --scheme direct --scheme indirect --out "$out/stops-rk4-1e-4-seed1"
calc stops-ulp-apart -F, 'FNR == 1 { f++ } f == 1 && FNR > 1 { q[FNR] = $2; z[FNR] = $19 }
  f == 2 && FNR > 1 && !done && $2 != q[FNR] && ($2 - q[FNR] > 1e-15 || q[FNR] - $2 > 1e-15) {
    printf "q1 first differs by more than 1e-15 at t = %s s (ζ = %.3g and %.3g)\n", $1, z[FNR], $19; done = 1 }' \
  "$out/stops-rk4-1e-4-seed1/direct.csv" "$out/stops-ulp/direct.csv"
# The first 0.3 s at a 0.1-ms output step, and what the actuator makes of τ_c there.
run paper-printed-0.3s run --config scenarios/paper-printed.json --tf 0.3 --out-dt 1e-4 --scheme direct \
  --scheme indirect --out "$out/paper-printed-0.3s"
calc paper-printed-0.3s-gain -F, 'NR > 1 && $12 != 0 {
    g = $14 / $12; if (g < 0) g = -g; n++; if (g < 1e-3) small++; if (min == "" || g < min) min = g
    a = $12 < 0 ? -$12 : $12; if (a > peak) peak = a }
  END { printf "rows %d, tau1/tau_c1 below 1e-3 in %d (%.1f %%), smallest %.3g, largest |tau_c1| %.3g N·m\n", n, small, 100 * small / n, min, peak }' \
  "$out/paper-printed-0.3s/direct.csv"
"$els" figures --config scenarios/paper-printed.json --tf 0.3 --out-dt 1e-4 --out docs/figures/paper-printed-0.3s

# 2. kappa-c: the runs, noise off, 20 seeds, step and tolerance, a matched gain, one step for all.
run kappa-c run --config scenarios/kappa-c.json --out "$out/kappa-c"
run kappa-c-no-noise run --config scenarios/kappa-c.json --no-noise --out "$out/kappa-c-no-noise"
run kappa-c-seeds ensemble --config scenarios/kappa-c.json --seeds 20 --out "$out/kappa-c-seeds"
run kappa-c-dt convergence --config scenarios/kappa-c.json --integrator rk4 --step 1e-3 --step 1e-4 --step 1e-5
run kappa-c-tol convergence --config scenarios/kappa-c.json --scheme direct --scheme indirect --scheme damwooc \
  --scheme iamwooc --tolerance 3e-5 --tolerance 1e-6 --tolerance 1e-8
run kappa-c-smc-dt convergence --config scenarios/kappa-c.json --scheme smc --integrator euler \
  --step 2.5e-5 --step 1.25e-5 --step 6.25e-6
calc kappa-c-offset -F, 'NR > 1 && $1 >= 10 { e = $6; if (min == "" || e < min) min = e; if (max == "" || e > max) max = e; s += e; n++ }
  $1 == 10 || $1 == 20 || $1 == 30 || $1 == 40 { z = z sprintf(" ζ(%d) = %.4f", $1, $19) }
  END { printf "e1,1 over [10, 40] s: mean %.4f, min %.4f, max %.4f rad;%s\n", s / n, min, max, z }' \
  "$out/kappa-c-no-noise/direct.csv"
run kappa-c-matched run --config docs/readings/kappa-c-matched.json --scheme damwooc --scheme iamwooc \
  --out "$out/kappa-c-matched"
run kappa-c-rk4-1e-5 run --config scenarios/kappa-c.json --integrator rk4 --dt 1e-5 --no-noise --out "$out/kappa-c-rk4-1e-5"
run kappa-c-euler-1e-5 run --config scenarios/kappa-c.json --integrator euler --dt 1e-5 --no-noise --out "$out/kappa-c-euler-1e-5"
run kappa-c-400s run --config scenarios/kappa-c.json --tf 400 --scheme direct --scheme indirect --scheme damwooc \
  --scheme iamwooc --out "$out/kappa-c-400s"
for scheme in direct indirect damwooc iamwooc; do
  calc "kappa-c-400s-$scheme" -F, -v s="$scheme" 'NR > 1 && $19 > 4.71238898 { printf "%s: ζ first above 3π/2 at t = %s s\n", s, $1; exit }' \
    "$out/kappa-c-400s/$scheme.csv"
done
run kappa-c-400s-rk4 run --config scenarios/kappa-c.json --tf 400 --integrator rk4 --dt 1e-4 --scheme direct \
  --scheme indirect --out "$out/kappa-c-400s-rk4"
"$els" figures --config scenarios/kappa-c.json --out docs/figures/kappa-c
"$els" figures --config scenarios/kappa-c.json --tf 400 --out docs/figures/kappa-c-400s

# 3. gentle-start: the runs, noise off, 20 seeds, step and tolerance, a matched gain, one step for all, 40 s.
run gentle-start run --config scenarios/gentle-start.json --out "$out/gentle-start"
run gentle-start-no-noise run --config scenarios/gentle-start.json --no-noise --out "$out/gentle-start-no-noise"
run gentle-start-seeds ensemble --config scenarios/gentle-start.json --seeds 20 --out "$out/gentle-start-seeds"
run gentle-start-dt convergence --config scenarios/gentle-start.json --integrator rk4 --scheme direct \
  --scheme indirect --step 1e-4 --step 1e-5 --step 1e-6
run gentle-start-1s-dt convergence --config scenarios/gentle-start.json --integrator rk4 --scheme direct \
  --scheme indirect --tf 1 --step 1e-5 --step 1e-6 --step 1e-7
run gentle-start-tol convergence --config scenarios/gentle-start.json --scheme direct --scheme indirect \
  --scheme damwooc --scheme iamwooc --tolerance 1e-5 --tolerance 1e-6 --tolerance 1e-8
run gentle-start-tol-no-noise convergence --config scenarios/gentle-start.json --scheme direct --scheme indirect \
  --no-noise --tolerance 1e-5 --tolerance 1e-6 --tolerance 1e-8
run gentle-start-smc-dt convergence --config scenarios/gentle-start.json --scheme smc --integrator euler \
  --step 2.5e-5 --step 1.25e-5 --step 6.25e-6
calc gentle-start-psi-mean -F, 'NR > 1 { for (i = 0; i < 2; i++) { e = $(6 + i); psi[i] += 0.3 / (0.0484 - e * e) }; n++ }
  END { printf "mean ψ over the direct run: %.4f, %.4f\n", psi[0] / n, psi[1] / n }' "$out/gentle-start/direct.csv"
run gentle-start-matched run --config docs/readings/gentle-start-matched.json --scheme damwooc --scheme iamwooc \
  --out "$out/gentle-start-matched"
run gentle-start-matched-mean run --config docs/readings/gentle-start-matched-mean.json --scheme damwooc \
  --scheme iamwooc --out "$out/gentle-start-matched-mean"
run gentle-start-rk4-1e-5 run --config scenarios/gentle-start.json --integrator rk4 --dt 1e-5 --no-noise \
  --out "$out/gentle-start-rk4-1e-5"
run gentle-start-euler-1e-5 run --config scenarios/gentle-start.json --integrator euler --dt 1e-5 --no-noise \
  --out "$out/gentle-start-euler-1e-5"
for seed in 6 9 11 16; do
  run "gentle-start-seed-$seed-run" run --config scenarios/gentle-start.json --seed "$seed" --scheme indirect \
    --out "$out/gentle-start-seed-$seed"
  calc "gentle-start-seed-$seed" -F, -v s="$seed" 'NR > 1 && $19 > 4.71238898 { printf "seed %s: ζ first above 3π/2 at t = %s s\n", s, $1; exit }' \
    "$out/gentle-start-seed-$seed/indirect.csv"
done
run gentle-start-40s run --config scenarios/gentle-start.json --tf 40 --scheme direct --scheme indirect \
  --out "$out/gentle-start-40s"
run gentle-start-40s-rk4 run --config scenarios/gentle-start.json --tf 40 --integrator rk4 --dt 1e-4 \
  --scheme direct --scheme indirect --out "$out/gentle-start-40s-dt1e-4"
run gentle-start-40s-seeds ensemble --config scenarios/gentle-start.json --tf 40 --seeds 20 --scheme direct \
  --scheme indirect --out "$out/gentle-start-40s-seeds"
run gentle-start-matched-40s ensemble --config docs/readings/gentle-start-matched.json --tf 40 --seeds 20 \
  --scheme damwooc --scheme iamwooc --out "$out/gentle-start-matched-40s"
run gentle-start-40s-unmatched run --config scenarios/gentle-start.json --tf 40 --scheme damwooc --scheme iamwooc \
  --out "$out/gentle-start-40s-unmatched"
"$els" figures --config scenarios/gentle-start.json --out docs/figures/gentle-start

# 4. The surface vessel: the paper's gains on a second Euler-Lagrange system.
run initial-vessel-figure-eight initial --config scenarios/vessel-figure-eight.json
run vessel-figure-eight run --config scenarios/vessel-figure-eight.json --out "$out/vessel-figure-eight"
run vessel-figure-eight-no-noise run --config scenarios/vessel-figure-eight.json --no-noise --out "$out/vessel-figure-eight-no-noise"
run vessel-figure-eight-seeds ensemble --config scenarios/vessel-figure-eight.json --seeds 20 --out "$out/vessel-figure-eight-seeds"
run vessel-figure-eight-tol convergence --config scenarios/vessel-figure-eight.json --scheme direct --scheme indirect \
  --scheme damwooc --scheme iamwooc --tolerance 1e-5 --tolerance 1e-6 --tolerance 1e-8
run vessel-figure-eight-dt convergence --config scenarios/vessel-figure-eight.json --integrator rk4 --step 1e-3 --step 1e-4
run vessel-at-rest run --config scenarios/vessel-at-rest.json --out "$out/vessel-at-rest"
run vessel-at-rest-seeds ensemble --config scenarios/vessel-at-rest.json --seeds 20 --scheme direct --scheme indirect \
  --out "$out/vessel-at-rest-seeds"
"$els" figures --config scenarios/vessel-figure-eight.json --out docs/figures/vessel-figure-eight

# 5. Other readings.
run kappa-c-erf run --config docs/readings/kappa-c-erf.json --out "$out/kappa-c-erf"
run tight-bound run --config docs/readings/tight-bound.json --out "$out/tight-bound"

# 6. Digital implementation: rate sweeps and SMC's chattering against the plant step.
run rates-kappa-c rates --config scenarios/kappa-c.json --from 100 --to 100000 --out "$out/rates-kappa-c"
run rates-gentle-start rates --config scenarios/gentle-start.json --from 100 --to 100000 --out "$out/rates-gentle-start"
cp "$out/rates-kappa-c/rates.svg" docs/figures/rates-kappa-c.svg
for dt in 1e-3 2.5e-4 1e-4; do
  run "smc-1khz-dt$dt" run --config docs/readings/kappa-c-1khz.json --dt "$dt" --scheme smc --out "$out/smc-1khz-dt$dt"
done
for hz in 100 200; do
  run "smc-${hz}hz" run --config "docs/readings/kappa-c-${hz}hz.json" --scheme smc --out "$out/smc-${hz}hz"
done
for dt in 5e-4 2.5e-4; do
  run "smc-euler-dt$dt" run --config scenarios/kappa-c.json --dt "$dt" --scheme smc --out "$out/smc-euler-dt$dt"
done
# 7. Plant uncertainty.
run kappa-c-plant20 ensemble --config scenarios/kappa-c.json --seeds 20 --perturb plant=20% --out "$out/kappa-c-plant20"
run kappa-c-plant20-no-noise ensemble --config scenarios/kappa-c.json --seeds 20 --perturb plant=20% --no-noise \
  --out "$out/kappa-c-plant20-no-noise"

# 8. Where the constrained laws run: stop time over κ_c and the initial error as a
# fraction of its bound (e0/kappa, rows k/22 so that the printed 20/22 and
# gentle-start's 5/22 are cells), on gentle-start's integrator, 10 s, seed 1.
for scheme in direct indirect; do
  run "map-$scheme" sweep --config scenarios/gentle-start.json --vary task.kappa_c=1.02:2.22:25 \
    --vary e0/kappa=0.045454545454545456:0.9545454545454546:21 --scheme "$scheme" --metric stop_time \
    --mark paper-printed=1.22,0.9090909090909091 --mark gentle-start=1.22,0.22727272727272727 \
    --mark "kappa-c (κ = 1.22)=2.22,0.16393442622950818" --out "$out/map-$scheme"
  calc "map-$scheme-read" -F, 'NR > 1 && $3 != "" {
      f = sprintf("%.4f", $2); if (!(f in n)) row[++rows] = f; n[f]++
      if ($3 == 1) ran[f]++; else { stopped++; if ($4 < 0.25) early++; if ($1 + 0 > last[f]) last[f] = $1 + 0 }
      if ($1 == "1.22") col = col sprintf(" %.4f %s;", $2, $3 == 1 ? "ran" : sprintf("stopped at %.4g s", $4)) }
    END { for (i = 1; i <= rows; i++) { f = row[i]
        printf "e0/kappa = %s: %2d of %d ran the horizon; largest κ_c that stopped: %s\n", f, ran[f], n[f], (f in last) ? last[f] : "none" }
      printf "stopped %d cells, %d of them within 0.25 s\nκ_c = 1.22:%s\n", stopped, early, col }' \
    "$out/map-$scheme/grid.csv"
  cp "$out/map-$scheme/heatmap.svg" "docs/figures/map-$scheme.svg"
done
# 10. The claims C1-C8, checked: every check's verdict, into docs/reproduction.md.
run claims claims --out "$out/claims" --doc docs/reproduction.md
# 11. The n-link arm over its number of links, with its joints' damping and without.
run scale scale --config scenarios/nlink-3.json --repeat 3 --out "$out/scale"
cp "$out/scale/scale.svg" docs/figures/scale.svg
run scale-no-damping scale --config docs/readings/nlink-no-damping.json --repeat 3 --out "$out/scale-no-damping"
cp "$out/scale-no-damping/scale.svg" docs/figures/scale-no-damping.svg
echo "study outputs in $out, figures in docs/figures"
