// The page's two WASM modules as scripts/build-wasm.sh builds them: the first
// screen's (els_playground) leaves out the rate study, the map, the ensembles and
// the claims, which only the explorer's (els_explorer) has, and stays within its
// size budget.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { statSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

const pkg = (file) => new URL(`../../www/pkg/${file}`, import.meta.url);
/** What only the explorer's panels and workers use. */
const EXPLORER = ['rateStudy', 'rateReport', 'mapAxes', 'MapJob', 'MapCells', 'EnsembleMembers', 'EnsembleRuns', 'claimSeeds', 'ClaimPlan'];
/** The first screen's module, gzip -9 as build-wasm.sh reports it, at most this many
 *  bytes (the one module that held the explorer too: 469,782; the goal is
 *  250 KB, see docs/performance.md for what the rest weighs). */
const BUDGET = 380_000;

test('the first screen\'s module has none of the explorer\'s exports; the explorer\'s has them and the rest', async () => {
  const first = await import(pkg('els_playground.js'));
  const explorer = await import(pkg('els_explorer.js'));
  for (const name of EXPLORER) {
    assert.equal(first[name], undefined, `the first screen's module exports ${name}`);
    assert.equal(typeof explorer[name], 'function', `the explorer's module lacks ${name}`);
  }
  for (const name of Object.keys(first)) assert.ok(name in explorer, `the explorer's module lacks ${name}`);
});

test('the first screen\'s module is within its size budget, gzipped', () => {
  const sizes = Object.fromEntries(['els_playground', 'els_explorer'].map((name) => {
    const file = fileURLToPath(pkg(`${name}_bg.wasm`));
    return [name, { raw: statSync(file).size, gzipped: execFileSync('gzip', ['-9c', file], { maxBuffer: 1 << 24 }).length }];
  }));
  console.log(Object.entries(sizes).map(([name, s]) => `${name}: ${s.raw} B, ${s.gzipped} B gzipped`).join('; '));
  assert.ok(sizes.els_playground.gzipped <= BUDGET, `the first screen's module is ${sizes.els_playground.gzipped} B gzipped, over its budget of ${BUDGET} B`);
});
