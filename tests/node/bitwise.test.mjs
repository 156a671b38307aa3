// The native build and the WASM build give the same bytes: for every preset and
// scheme, `els run` and the WASM module write identical CSV traces (every f64
// printed in its shortest round-trip form, so equal text means equal bits).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { wasm, repo } from './wasm.mjs';

const els = join(repo, 'target/release/els');
const schemes = ['direct', 'indirect', 'smc', 'damwooc', 'iamwooc'];

for (const preset of ['paper-printed', 'kappa-c', 'gentle-start', 'vessel-figure-eight', 'vessel-at-rest']) {
  test(`native and WASM traces are identical: ${preset}`, () => {
    const out = mkdtempSync(join(tmpdir(), 'els-bits-'));
    try {
      const config = join(repo, 'scenarios', `${preset}.json`);
      execFileSync(els, ['run', '--config', config, '--out', out], { stdio: 'pipe' });
      const scenario = JSON.parse(readFileSync(config, 'utf8'));
      for (const scheme of schemes) {
        const run = wasm.runScheme(scenario, scheme);
        const ours = run.csv();
        run.free();
        const native = readFileSync(join(out, `${scheme}.csv`), 'utf8');
        assert.ok(native.split('\n').length > 10, `${preset}/${scheme} has rows`);
        assert.equal(ours.length, native.length, `${preset}/${scheme}: same length`);
        assert.ok(ours === native, `${preset}/${scheme}: identical bytes`);
      }
    } finally {
      rmSync(out, { recursive: true, force: true });
    }
  });
}
