#!/usr/bin/env bash
# npm start: set up what is missing, build the WASM, serve www/ on localhost.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build-wasm.sh
exec node scripts/serve.mjs
