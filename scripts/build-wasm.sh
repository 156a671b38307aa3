#!/usr/bin/env bash
# Builds the WASM module for the page into www/pkg: wasm-pack with its own wasm-opt
# off (it would download one), then npm binaryen's wasm-opt -O3 as a post-step.
set -euo pipefail
cd "$(dirname "$0")/.."
wasm-pack build --release --target web --out-dir www/pkg --no-typescript --no-pack
wasm=www/pkg/els_playground_bg.wasm
node_modules/.bin/wasm-opt -O3 --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext \
  --enable-mutable-globals "$wasm" -o "$wasm.opt"
mv "$wasm.opt" "$wasm"
printf '[build] %s: %s bytes, %s gzipped\n' "$wasm" "$(wc -c <"$wasm")" "$(gzip -9c "$wasm" | wc -c)"
