#!/usr/bin/env bash
# npm run bench: native timings and errors against cached references, the same
# cases in WASM under node, and the page's control-change-to-plot time in chromium.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --browser
bash scripts/build-wasm.sh
cargo bench --bench simulate
node scripts/bench-wasm.mjs
node scripts/bench-page.mjs
bash scripts/bench-ensemble.sh
