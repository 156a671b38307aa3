#!/usr/bin/env bash
# npm run build: the finished static site in dist/ (page, scripts, WASM, presets,
# docs), ready to copy to any static host.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build-wasm.sh
rm -rf dist
mkdir -p dist
cp -r www/. dist/
rm -f dist/pkg/.gitignore
cp -r scenarios dist/scenarios
mkdir -p dist/docs && cp -r docs/. dist/docs/
echo "[build] static site written to dist/ ($(du -sh dist | cut -f1)); serve it with: node scripts/serve.mjs dist"
