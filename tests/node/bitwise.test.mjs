// The native build and the WASM build give the same bytes: for every preset and
// scheme, `els run` and the WASM module write identical CSV traces (every f64
// printed in its shortest round-trip form, so equal text means equal bits).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { wasm, nlink, repo } from './wasm.mjs';

const els = join(repo, 'target/release/els');
const schemes = ['direct', 'indirect', 'smc', 'damwooc', 'iamwooc'];

// The n-link arm runs in its own module (the first screen's and the explorer's leave it out).
for (const preset of ['paper-printed', 'kappa-c', 'gentle-start', 'vessel-figure-eight', 'vessel-at-rest', 'nlink-3', 'nlink-6']) {
  const module = preset.startsWith('nlink') ? nlink : wasm;
  test(`native and WASM traces are identical: ${preset}`, () => {
    const out = mkdtempSync(join(tmpdir(), 'els-bits-'));
    try {
      const config = join(repo, 'scenarios', `${preset}.json`);
      execFileSync(els, ['run', '--config', config, '--out', out], { stdio: 'pipe' });
      const scenario = JSON.parse(readFileSync(config, 'utf8'));
      for (const scheme of schemes) {
        const run = module.runScheme(scenario, scheme);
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

test('a streamed run gives the same bytes, and its chunks make up its trace', () => {
  const scenario = JSON.parse(readFileSync(join(repo, 'scenarios', 'kappa-c.json'), 'utf8'));
  scenario.sim = { ...scenario.sim, t_f: 3 };
  for (const scheme of ['direct', 'smc']) {
    const plain = wasm.runScheme(scenario, scheme);
    const csv = plain.csv();
    const columns = plain.columns();
    plain.free();
    const seen = {};
    let chunks = 0;
    const streamed = wasm.runScheme(scenario, scheme, undefined, (rows, from) => {
      chunks += 1;
      for (const [name, values] of Object.entries(rows)) {
        const have = seen[name] ?? [];
        assert.ok(values.length === 0 || have.length === from, `${name}: rows arrive in order`);
        seen[name] = [...have, ...values];
      }
    }, 25);
    assert.ok(streamed.csv() === csv, `${scheme}: identical bytes`);
    streamed.free();
    assert.ok(chunks >= 12, `${scheme}: ${chunks} chunks`);
    for (const [name, values] of Object.entries(columns)) assert.deepEqual(seen[name], [...values], `${scheme}: ${name}`);
  }
});

test('digital runs (sampled, delayed, quantised) give the native bytes in WASM', () => {
  const out = mkdtempSync(join(tmpdir(), 'els-bits-digital-'));
  try {
    const scenario = JSON.parse(readFileSync(join(repo, 'scenarios', 'kappa-c.json'), 'utf8'));
    scenario.sim = { ...scenario.sim, t_f: 5, out_dt: 0.001 };
    scenario.digital = { ts: 0.0005, delay: 1, q_counts: 65536, dq: 'difference', tau_bits: 12 };
    const config = join(out, 'digital.json');
    writeFileSync(config, JSON.stringify(scenario));
    execFileSync(els, ['run', '--config', config, '--out', out], { stdio: 'pipe' });
    for (const scheme of schemes) {
      const run = wasm.runScheme(scenario, scheme);
      const ours = run.csv();
      run.free();
      const native = readFileSync(join(out, `${scheme}.csv`), 'utf8');
      assert.ok(native.split('\n').length > 10, `digital ${scheme} has rows`);
      assert.ok(ours === native, `digital ${scheme}: identical bytes`);
    }
  } finally {
    rmSync(out, { recursive: true, force: true });
  }
});
