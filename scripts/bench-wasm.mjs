// `npm run bench`, WASM half: times the cases the native bench wrote to
// .bench-cache/cases.json in the WASM build under node (median of several runs
// after a warm-up) and prints them beside the native times; then the cost of
// streaming, a run handing its rows to a callback as the page's worker takes them.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

const root = fileURLToPath(new URL('..', import.meta.url));
const pkg = await import(`${root}www/pkg/els_playground.js`);
pkg.initSync({ module: readFileSync(`${root}www/pkg/els_playground_bg.wasm`) });
const cases = JSON.parse(readFileSync(`${root}.bench-cache/cases.json`, 'utf8'));
// At least 5 runs after a warm-up, more for short cases (up to 21 within about 2 s):
// this machine's timings are noisy.
const MIN_RUNS = 5;
const MAX_RUNS = 21;
const BUDGET_MS = 2000;

function medianMs(scenario, scheme, ...watch) {
  pkg.runScheme(scenario, scheme, ...watch).free();
  const times = [];
  const sum = () => times.reduce((a, b) => a + b, 0);
  while (times.length < MIN_RUNS || (times.length < MAX_RUNS && sum() < BUDGET_MS)) {
    const t0 = performance.now();
    const run = pkg.runScheme(scenario, scheme, ...watch);
    times.push(performance.now() - t0);
    run.free();
  }
  times.sort((a, b) => a - b);
  return times[times.length >> 1];
}

const pad = (s, n) => String(s).padEnd(n);
const num = (v, n, d = 2) => v.toFixed(d).padStart(n);
console.log('\nWASM under node (median of 5-21 runs after a warm-up) beside native');
console.log(`${pad('preset', 14)} ${pad('scheme', 9)} ${pad('integrator', 13)} ${'native ms'.padStart(10)} ${'wasm ms'.padStart(10)} ${'ratio'.padStart(6)}`);
const totals = {};
for (const c of cases) {
  const ms = medianMs(c.scenario, c.scheme);
  totals[c.preset] = (totals[c.preset] ?? 0) + ms;
  console.log(`${pad(c.preset, 14)} ${pad(c.scheme, 9)} ${pad(c.integrator, 13)} ${num(c.native_ms, 10)} ${num(ms, 10)} ${num(ms / c.native_ms, 6)}`);
}
for (const [preset, ms] of Object.entries(totals)) console.log(`total WASM, ${preset}, five schemes one after another: ${ms.toFixed(1)} ms`);

// Streaming as the page's worker does it: progress reports, and the new rows every
// 1/80 of the horizon, joined into one typed array per column every 1/40.
console.log('\nstreaming cost (WASM under node, median of 5-21 runs): progress + chunks against a plain run');
for (const c of cases.filter((c) => c.preset === 'kappa-c')) {
  const points = Math.round(c.scenario.sim.t_f / c.scenario.sim.out_dt) + 1;
  const flushRows = Math.max(1, Math.ceil(points / 40));
  let pending = null;
  const flush = () => {
    for (const parts of Object.values(pending.columns)) {
      const all = new Float64Array(parts.reduce((n, a) => n + a.length, 0));
      let k = 0;
      for (const a of parts) { all.set(a, k); k += a.length; }
    }
    pending = null;
  };
  const chunk = (rows) => {
    if (!pending) pending = { rows: 0, columns: Object.fromEntries(Object.keys(rows).map((k) => [k, []])) };
    for (const [name, values] of Object.entries(rows)) pending.columns[name].push(values);
    pending.rows += rows.t.length;
    if (pending.rows >= flushRows) flush();
  };
  const plain = medianMs(c.scenario, c.scheme);
  const streamed = medianMs(c.scenario, c.scheme, () => {}, chunk, Math.max(1, Math.floor(points / 80)));
  console.log(`${pad(c.preset, 14)} ${pad(c.scheme, 9)} plain ${num(plain, 8)} ms, streamed ${num(streamed, 8)} ms: ${num(((streamed - plain) / plain) * 100, 5, 1)} %`);
}
