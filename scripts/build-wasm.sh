#!/usr/bin/env bash
# Builds the page's three WASM modules into www/pkg: the first screen's,
# els_playground (the crate without its `explorer` and `nlink` features: runs,
# charts, catalog); the explorer's, els_explorer (with `explorer`: also the rate
# study, the map and the ensemble members' runs), which the page loads when one of
# those panels is first opened or it is idle; and the n-link arm's, els_nlink (with
# both: the n-link arm's simulation besides), which the page loads when that plant is
# first run. Each is wasm-pack with its own wasm-opt off (it would download one), then
# npm binaryen's wasm-opt -O3 as a post-step. Each feature set has a target dir of
# its own (target/explorer, target/nlink): they would overwrite each other's cdylib
# in one and so rebuild the crate on every run.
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
# The n-link module's first build starts from the explorer's compiled dependencies.
nlink_target="${CARGO_TARGET_DIR:-target}/nlink"
[ -d "$nlink_target" ] || [ ! -d "${CARGO_TARGET_DIR:-target}/explorer" ] || cp -r "${CARGO_TARGET_DIR:-target}/explorer" "$nlink_target"
build els_nlink "$nlink_target"
build els_explorer "${CARGO_TARGET_DIR:-target}/explorer" --no-default-features --features explorer
build els_playground "${CARGO_TARGET_DIR:-target}" --no-default-features
