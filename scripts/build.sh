#!/usr/bin/env bash
# npm run build: the finished static site in dist/ (page, scripts, WASM, presets,
# lessons, docs), ready to copy to any static host. Each of the three modules (the first
# screen's, the explorer's and the n-link arm's) is named by its content hash
# (pkg/els_playground_bg.<16 hex>.wasm, pkg/els_explorer_bg.<16 hex>.wasm, main.js
# pointed at them), so a host may cache them for good; every compressible file
# gets a brotli (.br) and a gzip (.gz) copy beside it for hosts that serve those
# (scripts/serve.mjs does). Last, dist/packages/ gets each lesson's course packages
# (SCORM 1.2, SCORM 2004 and cmi5 zips of the site: scripts/course-packages.mjs).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build-wasm.sh
rm -rf dist
mkdir -p dist
cp -r www/. dist/
rm -f dist/pkg/.gitignore
cp -r scenarios dist/scenarios
cp -r lessons dist/lessons
mkdir -p dist/docs && cp -r docs/. dist/docs/
# Each module named by its content hash, and main.js pointed at it.
modules=()
for name in els_playground els_explorer els_nlink; do
  hash=$(sha256sum "dist/pkg/${name}_bg.wasm" | cut -c1-16)
  mv "dist/pkg/${name}_bg.wasm" "dist/pkg/${name}_bg.$hash.wasm"
  grep -q "'../pkg/${name}_bg.wasm'" dist/js/main.js \
    || { echo "[build] dist/js/main.js does not name ../pkg/${name}_bg.wasm: cannot point it at the hashed module" >&2; exit 1; }
  sed -i "s|'../pkg/${name}_bg.wasm'|'../pkg/${name}_bg.$hash.wasm'|" dist/js/main.js
  modules+=("pkg/${name}_bg.$hash.wasm")
done
node --input-type=module - dist <<'JS'
import { readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { extname, join } from 'node:path';
import { brotliCompressSync, constants, gzipSync } from 'node:zlib';
import { COMPRESSIBLE } from './scripts/serve.mjs';
const walk = (dir) => readdirSync(dir, { withFileTypes: true })
  .flatMap((e) => (e.isDirectory() ? walk(join(dir, e.name)) : [join(dir, e.name)]));
let raw = 0, br = 0, gz = 0;
for (const file of walk(process.argv[2]).filter((f) => COMPRESSIBLE.has(extname(f)))) {
  const body = readFileSync(file);
  const b = brotliCompressSync(body, { params: { [constants.BROTLI_PARAM_QUALITY]: 11, [constants.BROTLI_PARAM_SIZE_HINT]: body.length } });
  const g = gzipSync(body, { level: 9 });
  writeFileSync(`${file}.br`, b);
  writeFileSync(`${file}.gz`, g);
  [raw, br, gz] = [raw + body.length, br + b.length, gz + g.length];
}
console.log(`[build] .br and .gz beside every compressible file: ${raw} B raw, ${br} B brotli, ${gz} B gzip`);
JS
node scripts/course-packages.mjs dist dist/packages
echo "[build] static site written to dist/ ($(du -sh dist | cut -f1)); modules ${modules[*]}; serve it with: node scripts/serve.mjs dist"
