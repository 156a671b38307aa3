// `npm run bench`, WASM half: times the cases the native bench wrote to
// .bench-cache/cases.json in the WASM build under node (median of several runs
// after a warm-up) and prints them beside the native times.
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

function medianMs(scenario, scheme) {
  pkg.runScheme(scenario, scheme).free();
  const times = [];
  const sum = () => times.reduce((a, b) => a + b, 0);
  while (times.length < MIN_RUNS || (times.length < MAX_RUNS && sum() < BUDGET_MS)) {
    const t0 = performance.now();
    const run = pkg.runScheme(scenario, scheme);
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
