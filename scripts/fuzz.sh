#!/usr/bin/env bash
# Fuzzes JSON → Scenario → short simulation with libFuzzer for a bounded time
# (default 600 s; `bash scripts/fuzz.sh 60` for one minute). Seeds from
# fuzz/corpus/scenario_sim (the presets); new inputs go to fuzz/corpus-run, crashes
# to fuzz/artifacts. cargo-fuzz needs nightly features: RUSTC_BOOTSTRAP lets this
# machine's stable toolchain provide them.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz --locked
mkdir -p fuzz/corpus-run
export RUSTC_BOOTSTRAP=1
cargo fuzz run --fuzz-dir fuzz scenario_sim fuzz/corpus-run fuzz/corpus/scenario_sim -- \
  -max_total_time="$seconds" -max_len=4096 -timeout=20 -print_final_stats=1
