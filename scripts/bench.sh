#!/usr/bin/env bash
# npm run bench: native timings and errors against cached references, the same
# cases in WASM under node, the page's control-change-to-plot time in chromium,
# Lighthouse's desktop and mobile figures for the built site, and the ensembles'
# parallel efficiency.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --browser
# The WASM module in www/pkg (the page bench) and the built site in dist/ (Lighthouse).
bash scripts/build.sh
cargo bench --bench simulate
node scripts/bench-wasm.mjs
node scripts/bench-page.mjs
node scripts/bench-lighthouse.mjs
bash scripts/bench-ensemble.sh
