#!/usr/bin/env bash
# npm test: every test, on a fresh machine too (set-up included). The same steps
# as CI: formatting, clippy on both targets, native tests, the same tests under
# wasm-pack in node, the node tests of the WASM build, and the browser tests.
set -euo pipefail
cd "$(dirname "$0")/.."
step() { printf '\n=== %s\n' "$*"; }

step "set-up"
bash scripts/setup.sh --browser

step "rustfmt and clippy (native and wasm32)"
cargo fmt --check
cargo clippy --release --all-targets -- -D warnings
cargo clippy --release --lib --target wasm32-unknown-unknown -- -D warnings

step "native tests (cargo test --release), property tests printing their case counts"
cargo test --release -- --nocapture

step "the same tests in WASM under node (wasm-pack test --node --release)"
wasm-pack test --node --release

step "WASM build for the page"
bash scripts/build-wasm.sh

step "node tests of the WASM build (API, native = WASM bit for bit)"
node --test tests/node/

step "browser tests (headless Debian chromium, playwright-core)"
node --test --test-concurrency=1 tests/browser/
