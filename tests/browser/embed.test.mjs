// The embed API and its locks, driven from a parent page on another origin: a field
// that `locked=` names or `controls=` leaves out holds through every path that loads
// a scenario (the map, a pin, a preset, a new hash, `set`); a burst of requests is
// one run answered at once; a field's invalid value reaches the parent as an event.
import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { start, openParent } from './harness.mjs';

const MAP = encodeURIComponent('vary=task.kappa_c=0.5:2:2;scheme=direct;metric=status;seeds=1');
const PIN = encodeURIComponent('preset=kappa-c&schemes=direct&task.kappa_c=0.5,0.5&sim.t_f=2');

describe('embed API', () => {
  let env;
  before(async () => { env = await start(); });
  after(async () => { await env.close(); });

  const parentOf = (query) => openParent(env, query);

  test('a locked field holds through the map, a pin, a preset, a new hash and set', async () => {
    const api = await parentOf(`embed=1&preset=kappa-c&schemes=direct&plots=tracking1,metrics,map&controls=direct.k&locked=task.kappa_c&task.kappa_c=1.5,1.5&sim.t_f=2&map=${MAP}&pin=${PIN}`);
    const { frame } = api;
    const locked = [1.5, 1.5];
    assert.deepEqual((await api.state()).scenario.task.kappa_c, locked);
    // The map's menus offer only what the student may change, and the link's map over
    // κ_c is refused, not run.
    const offered = await frame.locator('#map-x-field option, #map-y-field option').evaluateAll((os) => [...new Set(os.map((o) => o.value))].sort());
    assert.deepEqual(offered, ['', 'direct.k']);
    assert.match(await frame.locator('#map-error').innerText(), /^κ_c, .*: set by the course page, so this map cannot vary it/);
    assert.equal(await frame.locator('#map-section').getAttribute('data-state'), 'idle');
    // The link's pin differs from the scenario only in what the student may change.
    await frame.waitForFunction(() => document.querySelector('#pins li')?.dataset.ready === 'true', null, { timeout: 120_000 });
    assert.equal(await frame.locator('#pins li span').innerText(), 'pin 1: same scenario');
    // A map over k: a cell loads its k and nothing else.
    await frame.locator('#map-x-from').fill('2');
    await frame.locator('#map-x-to').fill('8');
    await frame.locator('#map-x-n').fill('2');
    await frame.locator('#map-run').click();
    await frame.waitForFunction(() => document.getElementById('map-section').dataset.state === 'done', null, { timeout: 120_000 });
    await api.run(async () => {
      await frame.focus('#map-image');
      await frame.press('#map-image', 'ArrowRight');
      await frame.press('#map-image', 'Enter');
    });
    let state = await api.state();
    assert.equal(state.changed['direct.k'], '2');
    assert.deepEqual(state.scenario.task.kappa_c, locked);
    // A preset from the course page and one from the (hidden) preset menu.
    await api.run(() => api.send({ type: 'els-playground:set', preset: 'gentle-start' }));
    state = await api.state();
    assert.equal(state.preset, 'gentle-start');
    assert.deepEqual(state.scenario.task.kappa_c, locked);
    // The course page's preset sets the fields it does not lock; the student's does not.
    const tf = state.scenario.sim.t_f;
    await api.run(() => frame.evaluate(() => {
      const select = document.getElementById('preset');
      select.value = 'paper-printed';
      select.dispatchEvent(new Event('change'));
    }));
    state = await api.state();
    assert.equal(state.preset, 'paper-printed');
    assert.deepEqual(state.scenario.task.kappa_c, locked);
    assert.equal(state.scenario.sim.t_f, tf, 'a field controls= leaves out keeps its value too');
    // set: the locked field is refused by name, the rest applied.
    let n = await api.count();
    await api.run(() => api.send({ type: 'els-playground:set', fields: { 'task.kappa_c': [0.5, 0.5], 'direct.k': 7 } }));
    const refused = (await api.since('els-playground:error', n)).find((e) => e.field === 'task.kappa_c');
    assert.match(refused?.message ?? '', /^κ_c, .* is locked \(locked=\): it keeps 1\.5,1\.5$/);
    state = await api.state();
    assert.equal(state.changed['direct.k'], '7');
    assert.deepEqual(state.scenario.task.kappa_c, locked);
    // A new hash (a permalink inside the frame) without the locks: they still hold.
    await api.run(() => frame.evaluate(() => { location.hash = '#preset=kappa-c&schemes=direct&task.kappa_c=0.5,0.5&direct.k=9'; }));
    state = await api.state();
    assert.equal(state.changed['direct.k'], '9');
    assert.deepEqual(state.scenario.task.kappa_c, locked);
    assert.equal(state.scenario.sim.t_f, tf);
    assert.equal(await frame.locator('.field[data-path="task.kappa_c"] input').first().isDisabled(), true);
    n = await api.count();
    await api.send({ type: 'els-playground:set', fields: { 'task.kappa_c': 0.4 } });
    assert.equal((await api.waitFor('els-playground:error', n)).field, 'task.kappa_c');
    assert.deepEqual(api.parent.errors, []);
    await api.parent.close();
  });

  test('a burst of requests is one run of the last state, answered at once; a set of the wrong form starts nothing', async () => {
    const api = await parentOf('embed=1&preset=kappa-c&schemes=direct&controls=direct.k&sim.t_f=2');
    let n = await api.count();
    // 10,000 sets of an unknown field, then get-state: answered within the bound,
    // and nothing runs.
    // Chromium delivers the burst to the frame's process over a second or more
    // (more on a busy machine): the frame notes when the get-state after it arrives,
    // so that its own answer is timed apart from the delivery.
    await api.frame.evaluate(() => window.addEventListener('message', (e) => {
      if (e.data?.type === 'els-playground:get-state') window.arrived = performance.timeOrigin + performance.now();
    }));
    const sent = await api.parent.evaluate(() => new Promise((resolve) => {
      for (let i = 0; i < 10_000; i++) window.send({ type: 'els-playground:set', fields: { 'plant.bogus': i } });
      const t0 = performance.timeOrigin + performance.now();
      window.addEventListener('message', (e) => {
        if (e.data?.type === 'els-playground:state' && e.data.id === 'burst') resolve({ t0, answered: performance.timeOrigin + performance.now() });
      });
      window.send({ type: 'els-playground:get-state', id: 'burst' });
    }));
    const arrived = await api.frame.evaluate(() => window.arrived);
    const answer = sent.answered - arrived;
    const total = sent.answered - sent.t0;
    console.log(`get-state after 10,000 sets: answered ${answer.toFixed(1)} ms after it arrived, ${Math.round(total)} ms after the parent sent the burst`);
    assert.ok(answer < 100, `answered ${answer} ms after the request arrived`);
    assert.ok(total < 10_000, `answered ${Math.round(total)} ms after the burst`);
    // Reported once per frame, with the number of requests each event stands for.
    const reports = await api.since('els-playground:error', n);
    assert.deepEqual([...new Set(reports.map((e) => e.message))], ['unknown field "plant.bogus"']);
    assert.equal(reports.reduce((sum, e) => sum + (e.count ?? 1), 0), 10_000);
    assert.ok(reports.length < 1000, `${reports.length} error events for the burst`);
    assert.equal((await api.since('els-playground:run-started', n)).length, 0, 'an unknown field starts nothing');
    // 1,000 valid sets: a handful of runs, the last value wins.
    n = await api.count();
    await api.parent.evaluate(() => { for (let i = 1; i <= 1000; i++) window.send({ type: 'els-playground:set', fields: { 'direct.k': i / 10 } }); });
    let state = await api.state();
    assert.equal(state.changed['direct.k'], '100');
    await api.parent.waitForFunction((k) => window.events.slice(k).some((e) => e.type === 'els-playground:run-finished'), n, { timeout: 120_000 });
    await api.parent.waitForTimeout(300);
    const started = (await api.since('els-playground:run-started', n)).length;
    assert.ok(started >= 1 && started <= 5, `${started} runs started for 1,000 sets`);
    assert.equal((await api.state()).scenario.direct.k, 100);
    // fields as a string, an array or a Map: refused, nothing applied or run.
    n = await api.count();
    await api.parent.evaluate(() => {
      window.send({ type: 'els-playground:set', fields: 'direct.k=5' });
      window.send({ type: 'els-playground:set', fields: [['direct.k', 5]] });
      window.send({ type: 'els-playground:set', fields: new Map([['direct.k', 5]]), schemes: ['smc'] });
    });
    await api.parent.waitForTimeout(500);
    const errors = await api.since('els-playground:error', n);
    for (const e of errors) assert.match(e.message, /^the set request was refused: fields must be an object of field paths and values/);
    assert.equal(errors.reduce((sum, e) => sum + (e.count ?? 1), 0), 3);
    assert.equal((await api.since('els-playground:run-started', n)).length, 0);
    state = await api.state();
    assert.equal(state.changed['direct.k'], '100');
    assert.deepEqual(state.schemes, ['direct']);
    assert.deepEqual(api.parent.errors, []);
    await api.parent.close();
  });

  test('an invalid value the page shows is posted to the parent as an error event naming the field', async () => {
    const api = await parentOf('embed=1&preset=kappa-c&schemes=direct&controls=direct.k&sim.t_f=2');
    let n = await api.count();
    const input = api.frame.locator('.field[data-path="direct.k"] input');
    await input.fill('abc');
    const typed = await api.waitFor('els-playground:error', n);
    assert.equal(typed.field, 'direct.k');
    assert.match(typed.message, /^k, .*: "abc" is not a number$/);
    assert.equal(typed.message, await api.frame.locator('.field[data-path="direct.k"] .error').innerText());
    // From set, the same; set again, reported again.
    await input.fill('5');
    await api.waitFor('els-playground:run-finished', n);
    for (let i = 0; i < 2; i++) {
      n = await api.count();
      await api.send({ type: 'els-playground:set', fields: { 'direct.k': -1 } });
      const set = await api.waitFor('els-playground:error', n);
      assert.equal(set.field, 'direct.k');
      assert.match(set.message, /^k, .* = -1: must be/);
    }
    assert.deepEqual(api.parent.errors, []);
    await api.parent.close();
  });
  test('a few thousand random messages and student edits never move a locked field, and the page keeps answering', async () => {
    // A seeded generator (mulberry32), so that a failure replays.
    let seed = 20_2611;
    const random = () => {
      seed = (seed + 0x6d2b79f5) | 0;
      let t = Math.imul(seed ^ (seed >>> 15), 1 | seed);
      t = (t + Math.imul(t ^ (t >>> 7), 61 | t)) ^ t;
      return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
    };
    const pick = (list) => list[Math.floor(random() * list.length)];
    const api = await parentOf('embed=1&preset=kappa-c&schemes=direct&controls=direct.k,direct.rho,schemes&locked=task.kappa_c,direct.sigma&task.kappa_c=1.5,1.5&direct.sigma=0.02&sim.t_f=1');
    const { frame, parent } = api;
    const locked = { kappa_c: [1.5, 1.5], sigma: 0.02 };
    const number = () => pick([random() * 40, -random() * 5, 0, 1e300, Number.NaN, '3', 'abc', '', '1e400', [1, 2], null, {}]);
    const field = () => pick(['direct.k', 'direct.rho', 'task.kappa_c', 'direct.sigma', 'task.q0', 'plant.m1', 'plant.bogus', '__proto__', 'constructor', '']);
    const generators = [
      () => ({ type: 'els-playground:set', fields: { [field()]: number() } }),
      () => ({ type: 'els-playground:set', fields: { 'direct.k': random() * 30 + 0.5, [field()]: number() } }),
      () => ({ type: 'els-playground:set', fields: { 'task.kappa_c': [random(), random()], 'direct.sigma': random() } }),
      () => ({ type: 'els-playground:set', preset: pick(['kappa-c', 'gentle-start', 'paper-printed', 'vessel-at-rest', 'nonsense', 7]) }),
      () => ({ type: 'els-playground:set', schemes: pick([['direct'], ['direct', 'smc'], ['indirect'], [], ['bogus'], 'direct', [1]]) }),
      () => ({ type: 'els-playground:set', fields: pick(['direct.k=5', [['direct.k', 5]], 5, true]) }),
      () => ({ type: 'els-playground:run' }),
      () => ({ type: 'els-playground:get-state', id: Math.floor(random() * 1e6) }),
      () => pick([null, 42, 'els-playground:set', [], {}, { type: 7 }, { type: 'els-playground:bogus' }, { type: 'other:set', fields: { 'task.kappa_c': [0.1, 0.1] } }]),
      () => JSON.parse('{"type":"els-playground:set","fields":{"__proto__":{"task.kappa_c":[0.2,0.2]},"direct.k":3}}'),
    ];
    // Messages from another origin that is not the frame's parent: a sibling frame
    // on the frame's own origin (the docs page).
    await parent.evaluate((src) => new Promise((resolve) => {
      const sibling = document.createElement('iframe');
      sibling.src = src;
      sibling.addEventListener('load', resolve, { once: true });
      document.body.append(sibling);
    }), `${env.base}docs/embedding.md`);
    const sibling = parent.frames().find((f) => f.url().endsWith('/docs/embedding.md'));
    const BATCHES = 20;
    const PER_BATCH = 150;
    const started = Date.now();
    for (let batch = 0; batch < BATCHES; batch++) {
      const messages = Array.from({ length: PER_BATCH }, () => pick(generators)());
      const foreign = Array.from({ length: 10 }, () => ({ type: 'els-playground:set', fields: { 'task.kappa_c': [random(), random()], 'direct.sigma': random() }, preset: 'gentle-start' }));
      await parent.evaluate((ms) => { for (const m of ms) window.send(m); }, messages);
      await sibling.evaluate((ms) => { for (const m of ms) window.parent.frames[0].postMessage(m, '*'); }, foreign);
      // The student edits the fields the lesson gives them, and tries the locked one.
      for (let i = 0; i < 3; i++) {
        const path = pick(['direct.k', 'direct.rho']);
        await frame.locator(`.field[data-path="${path}"] input`).fill(String(pick([random() * 20, -1, 'x', 12])));
      }
      if (random() < 0.5) await frame.locator('#scheme-toggles input[value=smc]').setChecked(random() < 0.5);
      assert.equal(await frame.locator('.field[data-path="task.kappa_c"] input').first().isDisabled(), true);
      const asked = Date.now();
      const state = await api.state();
      assert.ok(Date.now() - asked < 5000, `batch ${batch}: get-state answered after ${Date.now() - asked} ms`);
      // The last run's scenario and the fields as they stand (the next run's).
      assert.deepEqual(state.scenario.task.kappa_c, locked.kappa_c, `batch ${batch}: κ_c`);
      assert.equal(state.scenario.direct.sigma, locked.sigma, `batch ${batch}: σ`);
      assert.equal(state.changed['task.kappa_c'], '1.5,1.5', `batch ${batch}: ${JSON.stringify(state.changed)}`);
      assert.equal(state.changed['direct.sigma'], '0.02', `batch ${batch}: ${JSON.stringify(state.changed)}`);
      assert.deepEqual(await frame.locator('.field[data-path="task.kappa_c"] input').evaluateAll((xs) => xs.map((x) => x.value)), ['1.5', '1.5']);
      assert.deepEqual(api.parent.errors, [], `batch ${batch}: console errors`);
    }
    // After the storm a valid change still runs to the end, the locks held.
    await api.run(() => api.send({ type: 'els-playground:set', preset: 'kappa-c', schemes: ['direct'], fields: { 'direct.k': 4 } }));
    const state = await api.state();
    assert.equal(state.state, 'done');
    assert.deepEqual(state.scenario.task.kappa_c, locked.kappa_c);
    assert.equal(state.scenario.direct.sigma, locked.sigma);
    console.log(`${BATCHES * PER_BATCH} random messages in ${Date.now() - started} ms`);
    assert.deepEqual(api.parent.errors, []);
    await api.parent.close();
  });
});
