#!/usr/bin/env bash
# Parallel efficiency of `els ensemble`: the same ensemble on one thread and on
# every core; prints runs per second of each and the speed-up over the cores.
# SEEDS (default 40) and TF (default 2 s) set its size.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --bin els --quiet
els="${CARGO_TARGET_DIR:-target}/release/els"
seeds="${SEEDS:-40}"
tf="${TF:-2}"
cores="$(nproc)"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
run() {
    local start end
    start=$(date +%s.%N)
    RAYON_NUM_THREADS="$1" "$els" ensemble --config scenarios/kappa-c.json --tf "$tf" \
        --seeds "$seeds" --out "$out/$1" >/dev/null
    end=$(date +%s.%N)
    awk -v a="$start" -v b="$end" 'BEGIN { print b - a }'
}
runs=$((seeds * 5))
one=$(run 1)
all=$(run "$cores")
awk -v r="$runs" -v a="$one" -v b="$all" -v c="$cores" 'BEGIN {
    printf "ensemble of %d runs: 1 thread %.2f runs/s, %d threads %.2f runs/s; speed-up %.2f, efficiency %.0f %%\n",
        r, r / a, c, r / b, a / b, 100 * a / b / c
}'
cmp -s "$out/1/runs.csv" "$out/$cores/runs.csv" || { echo "runs.csv differs between thread counts" >&2; exit 1; }
