#!/usr/bin/env bash
# npm test: every test, on a fresh machine too (set-up included). The same steps
# as CI: formatting, clippy on both targets, native tests, the same tests under
# wasm-pack in node, the node tests of the WASM build, the browser tests, and the
# second implementation in Python (reference/) against the CLI.
#
# `npm test -- STAGE…` (or `bash scripts/test.sh STAGE…`) runs only the stages
# named, in their usual order: setup, lint, native, reference, wasm, build, node,
# browser.
# Each stage prints its time as it ends, and the run ends with every stage's time.
set -euo pipefail
cd "$(dirname "$0")/.."

STAGES=(setup lint native reference wasm build node browser)
if [ $# -eq 0 ]; then
  chosen=" ${STAGES[*]} "
else
  for name in "$@"; do
    [[ " ${STAGES[*]} " == *" $name "* ]] || { echo "unknown stage '$name'; the stages are: ${STAGES[*]}" >&2; exit 2; }
  done
  chosen=" $* "
fi
wanted() { [[ "$chosen" == *" $1 "* ]]; }

now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }
timings=()
started=$(now)
# step LABEL COMMAND…: runs one timed step of a stage.
step() {
  local label=$1 t0
  shift
  printf '\n=== %s\n' "$label"
  t0=$(now)
  "$@"
  local took
  took=$(since "$t0")
  printf '=== %s: %s s\n' "$label" "$took"
  timings+=("$(printf '%8s s  %s' "$took" "$label")")
}

# The times so far, on success or when a step fails.
report() {
  local rc=$?
  printf '\n=== times%s\n' "$([ "$rc" = 0 ] || echo " (a step failed)")"
  [ ${#timings[@]} -eq 0 ] || printf '%s\n' "${timings[@]}"
  printf '%8s s  total\n' "$(since "$started")"
}
trap report EXIT

if wanted setup; then
  step "set-up" bash scripts/setup.sh --browser --parallel
fi

if wanted lint; then
  step "rustfmt" cargo fmt --check
  step "scheme colours: 3:1 contrast on both themes, apart under colour-vision deficiencies (python3)" python3 scripts/colour-check.py
  step "clippy, native" cargo clippy --release --all-targets -- -D warnings
  step "clippy, wasm32 (library and its WASM tests)" cargo clippy --release --lib --tests --target wasm32-unknown-unknown -- -D warnings
  step "clippy, wasm32, the first screen's module (the library without its explorer feature)" \
    cargo clippy --release --lib --target wasm32-unknown-unknown --no-default-features -- -D warnings
fi

if wanted native; then
  step "native tests: build (cargo test --release --no-run)" cargo test --release --no-run
  step "native tests: run, property tests printing their case counts" cargo test --release -- --nocapture
  step "job arrays: docs/sharding.md's GNU parallel line, merged = the unsharded sweep" bash scripts/sharding-check.sh
fi

if wanted reference; then
  [ -x reference/.venv/bin/python ] || { echo "reference/.venv is missing: run 'bash scripts/setup.sh' (or the setup stage)" >&2; exit 1; }
  step "reference: build the CLI (cargo build --release --bin els)" cargo build --release --bin els
  step "reference: Python (Radau, Euler) against the CLI, kappa-c, 5 schemes, 2 s, noise off" \
    reference/.venv/bin/python reference/compare.py --check --tf 2 --presets kappa-c
fi

if wanted wasm; then
  step "the same tests in WASM under node (wasm-pack test --node --release)" wasm-pack test --node --release
fi

if wanted build; then
  step "WASM build for the page" bash scripts/build-wasm.sh
fi

if wanted node; then
  step "node tests of the WASM build (API, native = WASM bit for bit)" node --test tests/node/
fi

if wanted browser; then
  step "browser tests (headless Debian chromium, playwright-core; one server and one browser)" \
    node --test tests/browser/suite.mjs
fi

