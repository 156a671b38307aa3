// The claims as the explorer's module gives them to the page: the seed field's
// range, the plan of `els claims` (one scenario per run, its seed and horizon set),
// a run's outcome and words, and refusals that name what they refuse.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { explorer } from './wasm.mjs';

test('the seed field has the library\'s range and default', () => {
  assert.deepEqual(explorer.claimSeeds(), { label: 'Noise seeds per check', min: 1, max: 100, default: 20, integer: true });
});

test('the plan lists each run once, with its scenario, seed and horizon', () => {
  const plan = new explorer.ClaimPlan(1);
  const runs = plan.runs();
  // paper-printed 2, kappa-c 5 over 40 s and 2 over 400 s, gentle-start 3, tight-bound 4.
  assert.equal(runs.length, 16);
  const keys = new Set(runs.map((r) => `${r.preset}/${r.scheme}/${r.seed}/${r.t_f}`));
  assert.equal(keys.size, runs.length, 'each run once');
  for (const r of runs) {
    assert.equal(r.scenario.disturbance.seed, r.seed);
    assert.equal(r.scenario.sim.t_f, r.t_f);
  }
  assert.deepEqual(runs.filter((r) => r.t_f === 400).map((r) => r.scheme), ['direct', 'indirect']);
  assert.equal(new explorer.ClaimPlan(3).runs().length, 48);
  plan.free();
});

test('a run gives its outcome and how it ended in words; the verdicts want every run', () => {
  const plan = new explorer.ClaimPlan(1);
  const runs = plan.runs();
  const i = runs.findIndex((r) => r.preset === 'paper-printed' && r.scheme === 'direct');
  const { outcome, plain } = plan.run(i);
  assert.equal(outcome.status.status, 'barrier', 'the printed scenario breaks down');
  assert.ok(outcome.t_end < 1 && outcome.metrics.iae.length === 2);
  assert.match(plain, /^stopped at 0\.\d+ s: joint \d reached its error bound$/);
  assert.throws(() => plan.run(runs.length), (err) => err.field === 'run' && err.message === `run ${runs.length}: the plan has 16 runs`);
  assert.throws(() => plan.judge([outcome]), /^Error: 1 outcomes for 16 runs$/);
  assert.throws(() => plan.judge([{ status: 'fine' }]), /^Error: outcomes: .*Status/);
  plan.free();
});

test('a seed count out of range is refused, naming the field and its range', () => {
  for (const n of [0, 2.5, 101, NaN, -1]) {
    assert.throws(() => new explorer.ClaimPlan(n), (err) => err.field === 'seeds' && /must be a whole number from 1 to 100$/.test(err.message), String(n));
  }
});
