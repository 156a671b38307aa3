// The WASM module as JS sees it: metadata for building controls, owned copies of
// the traces, and JS Errors with readable messages for hostile input.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { wasm, nlink } from './wasm.mjs';

const short = { task: { kappa_d: [0, 0] }, sim: { t_f: 0.2 } };

test('fields carry label, unit, range and the paper default', () => {
  const fields = wasm.fields();
  const m1 = fields.find((f) => f.path === 'plant.m1');
  assert.equal(m1.default, 1.6);
  assert.equal(m1.unit, 'kg');
  assert.deepEqual(m1.min, { kind: 'exclusive', value: 0 });
  assert.ok(fields.find((f) => f.path === 'task.q0').per_joint);
  assert.deepEqual(fields.find((f) => f.path === 'nussbaum.function').kind, { choice: ['zeta2_cos', 'zeta2_sin', 'exp_cos'] });
  const groups = new Set(fields.map((f) => f.group));
  assert.equal(groups.size, 9);
  assert.ok(groups.has('Digital implementation'));
  assert.deepEqual(fields.find((f) => f.path === 'digital.dq').kind, { choice: ['exact', 'difference'] });
  assert.equal(fields.find((f) => f.path === 'digital.ts').default, 0, 'continuous time by default');
  // Each field names its own symbol, for short mentions ("pin 1: k = 16").
  const symbol = (list, path) => list.find((f) => f.path === path).symbol;
  assert.equal(symbol(fields, 'direct.k'), 'k');
  assert.equal(symbol(fields, 'task.kappa_c'), 'κ_c');
  assert.equal(symbol(fields, 'digital.delay'), '', 'a field without a symbol');
  assert.equal(symbol(wasm.fields('vessel'), 'plant.y_rdot'), 'Y_ṙ', 'not the label up to its first comma');
});

test('plants, their fields and the metric rows of a run come from the module', () => {
  assert.deepEqual(wasm.plants().map((p) => p.name), ['two_link_arm', 'vessel', 'nlink_arm_3', 'nlink_arm_4', 'nlink_arm_6'], 'the plants with a preset');
  assert.deepEqual(wasm.plants()[1].dofs.map((d) => d.symbol), ['x', 'y', 'ψ']);
  const vessel = wasm.fields('vessel');
  assert.ok(vessel.some((f) => f.path === 'plant.Iz' && f.default === 1.76));
  assert.ok(!vessel.some((f) => f.path === 'plant.m1'), 'no arm field on the vessel');
  assert.deepEqual(vessel.find((f) => f.path === 'task.q0').default.length, 3);
  assert.throws(() => wasm.fields('raft'), (err) => err.field === 'plant.model');
  const run = wasm.runScheme(short, 'direct');
  const rows = run.metricRows();
  run.free();
  const iae = rows.find((r) => r.label === 'IAE e1,1 [rad·s]');
  assert.equal(iae.cells[0].paper, '0.782');
  assert.match(iae.cells[0].text, /^\d\.\d{4}$/);
});

test('the n-link arm: its catalog in the first screen\'s module, its runs in its own', () => {
  const [arm] = wasm.plants().filter((p) => p.name === 'nlink_arm_4');
  assert.deepEqual([arm.label, arm.simulates, arm.view.kind, arm.view.links.length], ['Planar arm, 4 links', false, 'arm', 4]);
  assert.deepEqual(arm.dofs.map((d) => d.name), ['joint 1', 'joint 2', 'joint 3', 'joint 4']);
  assert.deepEqual(wasm.plants().filter((p) => p.simulates).map((p) => p.name), ['two_link_arm', 'vessel'], 'every plant but the n-link arm');
  const fields = wasm.fields('nlink_arm_4');
  assert.deepEqual(fields.find((f) => f.path === 'plant.m').default, [0.6, 0.6, 0.6, 0.6]);
  assert.equal(fields.find((f) => f.path === 'task.q0').default.length, 4);
  const scenario = { plant: { model: 'nlink_arm_4' }, task: { kappa_d: [0, 0, 0, 0] }, sim: { t_f: 0.2 } };
  assert.throws(() => wasm.runScheme(scenario, 'direct'), (err) => err.field === 'plant.model' && /n-link module/.test(err.message), 'the first screen\'s module names where the run is');
  const run = nlink.runScheme(scenario, 'direct');
  assert.equal(run.columns().q4.length, 21);
  run.free();
});

test('schemes and presets', () => {
  assert.deepEqual(wasm.schemes().map((s) => s.name), ['direct', 'indirect', 'smc', 'damwooc', 'iamwooc']);
  const presets = wasm.presets();
  assert.deepEqual(presets.map((p) => p.name), ['kappa-c', 'paper-printed', 'gentle-start', 'vessel-figure-eight', 'vessel-at-rest', 'nlink-3', 'nlink-4', 'nlink-6']);
  assert.deepEqual(presets.map((p) => p.plant), ['two_link_arm', 'two_link_arm', 'two_link_arm', 'vessel', 'vessel', 'nlink_arm_3', 'nlink_arm_4', 'nlink_arm_6']);
  assert.deepEqual(presets[0].overrides.task, { kappa_d: [0, 0] });
  assert.equal(presets[0].overrides.sim.integrator, 'auto');
  assert.deepEqual(presets[0].scenario.task.kappa_d, [0, 0]);
  const { title, description, ...printed } = presets[1].scenario;
  const { title: t0, description: d0, ...defaults } = wasm.defaultScenario();
  assert.deepEqual(defaults, printed, 'paper-printed is the default');
  assert.ok(title && description && t0 === '' && d0 === '');
});

test('each preset leads with one plain sentence and has a short menu label; hints print defaults to four digits', () => {
  for (const p of wasm.presets()) {
    assert.match(p.lead, /^[A-Z].*\.$/, p.name);
    assert.ok(!p.lead.includes('. ') && p.lead.length < p.description.length / 2, `${p.name}: one sentence, shorter than the note`);
    assert.ok(p.menu.startsWith(`${p.name}: `) && p.menu.length <= 34, `${p.name}: ${p.menu}`);
  }
  const vessel = wasm.fields('vessel');
  assert.equal(vessel.find((f) => f.path === 'task.kappa_d').default_text, '1,2,2.356');
  assert.equal(vessel.find((f) => f.path === 'task.kappa_d').default[2], 2.356194490192345, 'the value itself unrounded');
  assert.equal(wasm.fields().find((f) => f.path === 'task.q0').default_text, '0.2,1.1');
  assert.equal(wasm.fields().find((f) => f.path === 'sim.integrator').default_text, wasm.fields().find((f) => f.path === 'sim.integrator').default);
  const view = wasm.plants()[1].view;
  assert.deepEqual([view.kind, view.north, view.east], ['vessel', 1, 2], 'the figure of eight reaches 1 m north and 2 m east of its centre');
});

test('traces are owned copies that survive the run and memory growth', () => {
  const run = wasm.runScheme(short, 'direct');
  const t = run.column('t');
  assert.ok(t instanceof Float64Array);
  assert.equal(t.length, 21);
  run.free();
  // Grow WASM memory with a long run; the copy must be unaffected.
  const long = wasm.runScheme({ ...short, sim: { t_f: 20, out_dt: 0.001 } }, 'smc');
  long.free();
  assert.equal(t[20], 0.2);
});

test('hostile values give a JS Error naming the field, and the module stays usable', () => {
  const cyclic = { plant: {} };
  cyclic.plant.self = cyclic;
  const cases = [
    [{ plant: { m1: '1.6' } }, /^plant\.m1: invalid type: string/],
    [{ plant: { m1: null } }, /^plant\.m1: invalid type: null/],
    [{ plant: { g: NaN } }, /^plant\.g: invalid type: null/],
    [{ sim: { t_f: Infinity } }, /^sim\.t_f: invalid type: null/],
    [{ task: { q0: [0.2] } }, /^task\.q0 = \[0\.2\] is not allowed: needs 2 values, one per degree of freedom/],
    [{ task: { q0: [0.2, 1.1, 3] } }, /^task\.q0/],
    [{ plant: { get m1() { throw new Error('getter says no'); } } }, /^scenario: the object cannot be read as JSON: getter says no/],
    [cyclic, /^scenario: the object cannot be read as JSON/],
    [JSON.parse('{"__proto__": {"m1": 3}}'), /^__proto__: unknown field/],
    [JSON.parse('{"constructor": {}}'), /^constructor: unknown field/],
    ['a string', /^scenario: invalid type: string/],
    [{ network: { ell: 1e6 } }, /^network\.ell = 1000000 is not allowed/],
  ];
  for (const [scenario, pattern] of cases) {
    assert.throws(() => wasm.runScheme(scenario, 'direct'), (err) => err instanceof Error && pattern.test(err.message), String(pattern));
  }
  assert.throws(() => wasm.runScheme({ plant: { m1: -1 } }, 'direct'), (err) => err.field === 'plant.m1' && /must be > 0/.test(err.message), 'errors name their field');
  assert.throws(() => wasm.runScheme({ task: { kappa_d: [0, 1.5] } }, 'direct'), (err) => err.field === 'task.kappa_c[1]');
  assert.throws(() => wasm.runScheme(short, 'pid'), /scheme: unknown scheme "pid"/);
  const ok = wasm.runScheme(short, 'indirect');
  assert.equal(ok.metrics().status, 'ok');
  ok.free();
});

test('the charts are drawn where there is no document (node, a worker), their labels measured by the module', () => {
  assert.equal(typeof globalThis.document, 'undefined');
  const charts = new wasm.Charts(short);
  const run = wasm.runScheme(short, 'direct');
  charts.setRun('direct', run.columns(), run.end());
  run.free();
  const chart = charts.svg('tracking1', 600, 300);
  assert.match(chart.svg, /^<svg width="600" height="300"/);
  assert.match(chart.svg, /<text[^>]*>\s*Direct \(30\)\s*<\/text>/, 'the legend names the scheme');
  chart.free();
  charts.free();
});

test('the charts say what to look for, naming a stopped run once its metrics say how it ended', () => {
  const printed = wasm.presets().find((p) => p.name === 'paper-printed').scenario;
  const scenario = { ...printed, sim: { ...printed.sim, t_f: 0.5 } };
  const charts = new wasm.Charts(scenario);
  const results = Object.fromEntries(['direct', 'smc'].map((name) => {
    const run = wasm.runScheme(scenario, name);
    const out = { columns: run.columns(), metrics: run.metrics(), end: run.end() };
    run.free();
    return [name, out];
  }));
  assert.equal(results.direct.metrics.status, 'barrier');
  // While the runs have no metrics (still in progress), nothing is said of a stop.
  for (const [name, r] of Object.entries(results)) charts.setRun(name, r.columns);
  const running = charts.lookFor('error1');
  assert.match(running, /^Bound κ = 0\.22 rad\. Largest \|e1,1\|: Direct \(30\) [\d.]+ rad and SMC \[20\] 0\.2 rad/);
  assert.doesNotMatch(running, /stopped/);
  for (const [name, r] of Object.entries(results)) charts.setRun(name, r.columns, r.end);
  const done = charts.lookFor('error1');
  assert.ok(done.endsWith(`Direct (30) ${results.direct.metrics.plain}.`), done);
  assert.match(charts.lookFor('error1', ['smc']), /^Bound κ = 0\.22 rad\. Largest \|e1,1\|: SMC \[20\] 0\.2 rad \(inside/);
  assert.match(charts.lookFor('theta', ['smc']), /^Only the neuroadaptive laws/);
  assert.notEqual(charts.lookFor('error1', undefined, [0, 0.1]), done, 'another window, other numbers');
  assert.deepEqual(results.direct.end.status, { status: 'barrier', t: results.direct.metrics.stop_t, joint: results.direct.metrics.stop_joint });
  assert.throws(() => charts.setRun('smc', results.smc.columns, { ...results.smc.end, status: { status: 'melted' } }), /end: /);
  charts.free();
});
