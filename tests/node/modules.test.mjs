// The page's three WASM modules as scripts/build-wasm.sh builds them: the first
// screen's (els_playground) leaves out the rate study, the map, the ensembles and
// the claims, which the explorer's (els_explorer) has, and stays within its size
// budget; only the n-link module (els_nlink) simulates the n-link arm.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { statSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

const pkg = (file) => new URL(`../../www/pkg/${file}`, import.meta.url);
/** What only the explorer's panels and workers use. */
const EXPLORER = ['rateStudy', 'rateReport', 'mapAxes', 'MapJob', 'MapCells', 'EnsembleMembers', 'EnsembleRuns', 'claimSeeds', 'ClaimPlan', 'LessonPlan'];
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

test('only the n-link module simulates the n-link arm, and it has every export of the explorer\'s', async () => {
  const { readFileSync } = await import('node:fs');
  const load = async (name) => {
    const glue = await import(pkg(`${name}.js`));
    glue.initSync({ module: readFileSync(pkg(`${name}_bg.wasm`)) });
    return glue;
  };
  const [explorer, nlink] = [await load('els_explorer'), await load('els_nlink')];
  for (const name of Object.keys(explorer)) assert.ok(name in nlink, `the n-link module lacks ${name}`);
  const scenario = { plant: { model: 'nlink_arm_3' }, task: { kappa_d: [0, 0, 0] }, sim: { t_f: 0.1 } };
  assert.throws(() => explorer.runScheme(scenario, 'direct'), (err) => err.field === 'plant.model');
  const run = nlink.runScheme(scenario, 'direct');
  assert.equal(run.columns().q3.length, 11);
  run.free();
});

test('the first screen\'s module is within its size budget, gzipped', () => {
  const sizes = Object.fromEntries(['els_playground', 'els_explorer', 'els_nlink'].map((name) => {
    const file = fileURLToPath(pkg(`${name}_bg.wasm`));
    return [name, { raw: statSync(file).size, gzipped: execFileSync('gzip', ['-9c', file], { maxBuffer: 1 << 24 }).length }];
  }));
  console.log(Object.entries(sizes).map(([name, s]) => `${name}: ${s.raw} B, ${s.gzipped} B gzipped`).join('; '));
  assert.ok(sizes.els_playground.gzipped <= BUDGET, `the first screen's module is ${sizes.els_playground.gzipped} B gzipped, over its budget of ${BUDGET} B`);
});
