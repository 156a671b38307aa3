#!/usr/bin/env bash
# Builds the page's two WASM modules into www/pkg: the first screen's,
# els_playground (the crate without its `explorer` feature: runs, charts, catalog),
# and the explorer's, els_explorer (with it: also the rate study, the map and the
# ensemble members' runs), which the page loads when one of those panels is first
# opened. Each is wasm-pack with its own wasm-opt off (it would download one), then
# npm binaryen's wasm-opt -O3 as a post-step. The explorer's build has a target dir
# of its own (target/explorer): the two feature sets would overwrite each other's
# cdylib in one and so rebuild the crate on every run.
set -euo pipefail
cd "$(dirname "$0")/.."
# build NAME TARGET_DIR [CARGO ARGS…]: www/pkg/NAME.js and NAME_bg.wasm.
build() {
  local name=$1 target=$2 wasm=www/pkg/$1_bg.wasm
  shift 2
  CARGO_TARGET_DIR=$target wasm-pack build --release --target web --out-dir www/pkg --out-name "$name" --no-typescript --no-pack -- "$@"
  node_modules/.bin/wasm-opt -O3 --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext \
    --enable-mutable-globals "$wasm" -o "$wasm.opt"
  mv "$wasm.opt" "$wasm"
  printf '[build] %s: %s bytes, %s gzipped\n' "$wasm" "$(wc -c <"$wasm")" "$(gzip -9c "$wasm" | wc -c)"
}
build els_explorer "${CARGO_TARGET_DIR:-target}/explorer"
build els_playground "${CARGO_TARGET_DIR:-target}" --no-default-features
