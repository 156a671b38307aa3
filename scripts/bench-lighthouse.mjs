// `npm run bench`, Lighthouse half: Lighthouse (the pinned npm package) on the built
// site, dist/ served by scripts/serve.mjs, in Debian's headless chromium, for its
// desktop preset and its default (mobile) preset, with Lighthouse's default
// throttling, simulated, and only the performance category. Prints per preset the
// median of LIGHTHOUSE_RUNS runs (default 5; the presets alternate, a fresh chromium
// for each run) of the score, FCP, LCP, blocking time, layout shift, speed index,
// time to interactive and total transfer size, each run's figures under it, and the
// issue's goals met or missed. Beside them, a baseline measured in the same run:
// Lighthouse's own benchmarkIndex of each run (chromium's speed at that moment), and
// the native direct run on kappa-c (the CLI) before and after the Lighthouse runs.
// The full JSON reports go to artifacts/lighthouse/. A benchmark, not a test: a
// missed goal does not fail it. `npm run build` makes dist/ (scripts/bench.sh does).
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, readdirSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { cpus, loadavg, tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import * as chromeLauncher from 'chrome-launcher';
import lighthouse from 'lighthouse';
import desktopConfig from 'lighthouse/core/config/desktop-config.js';
import { serve } from './serve.mjs';

const repo = resolve(fileURLToPath(import.meta.url), '../..');
const dist = join(repo, 'dist');
const out = join(repo, 'artifacts', 'lighthouse');
const chromePath = process.env.CHROME_PATH ?? '/usr/bin/chromium';
const chromeFlags = ['--headless=new', '--no-sandbox'];

function fail(message) {
  console.error(`[bench-lighthouse] ${message}`);
  process.exit(1);
}

const runsText = process.env.LIGHTHOUSE_RUNS ?? '5';
if (!/^[1-9][0-9]?$/.test(runsText)) fail(`LIGHTHOUSE_RUNS must be a whole number from 1 to 99, not '${runsText}'`);
const runs = Number(runsText);
if (!existsSync(join(dist, 'index.html'))) fail(`${dist}/index.html is missing: run 'npm run build' first`);
if (!existsSync(chromePath)) fail(`no chromium at ${chromePath}: run 'bash scripts/setup.sh --browser', or set CHROME_PATH`);
// Debian's chromium is a wrapper script, which also writes a line of noise to stderr.
let browserVersion;
try {
  browserVersion = execFileSync(chromePath, ['--version'], { encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] }).trim();
} catch (e) {
  fail(`'${chromePath} --version' failed (${e.message.split('\n')[0]}): is it a chromium?`);
}
const module = readdirSync(join(dist, 'pkg')).find((f) => /^els_playground_bg\.[0-9a-f]{16}\.wasm$/.test(f));
if (!module) fail(`dist/pkg holds no hashed module: run 'npm run build' again`);

// The baseline's native direct run: the CLI, as `els run` is used, writing its files.
const targetDir = process.env.CARGO_TARGET_DIR ? resolve(process.env.CARGO_TARGET_DIR) : join(repo, 'target');
execFileSync('cargo', ['build', '--release', '--bin', 'els', '--quiet'], { cwd: repo, stdio: 'inherit' });
const scratch = join(tmpdir(), `els-bench-lighthouse-${process.pid}`);
function directRuns() {
  const ms = [];
  for (let i = 0; i < 5; i++) {
    const t0 = process.hrtime.bigint();
    execFileSync(join(targetDir, 'release', 'els'), ['run', '--config', 'scenarios/kappa-c.json', '--scheme', 'direct', '--out', scratch], { cwd: repo, stdio: 'ignore' });
    ms.push(Number(process.hrtime.bigint() - t0) / 1e6);
  }
  rmSync(scratch, { recursive: true, force: true });
  return median(ms);
}

function median(values) {
  const s = [...values].sort((a, b) => a - b);
  const m = s.length >> 1;
  return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
}

/** The figures printed per run, from the report's audits. */
const FIGURES = [
  ['score', null, (lhr) => lhr.categories.performance.score * 100, (v) => v.toFixed(0)],
  ['FCP', 'first-contentful-paint', null, (v) => `${v.toFixed(0)} ms`],
  ['LCP', 'largest-contentful-paint', null, (v) => `${v.toFixed(0)} ms`],
  ['TBT', 'total-blocking-time', null, (v) => `${v.toFixed(0)} ms`],
  ['CLS', 'cumulative-layout-shift', null, (v) => v.toFixed(3)],
  ['SI', 'speed-index', null, (v) => `${v.toFixed(0)} ms`],
  ['TTI', 'interactive', null, (v) => `${v.toFixed(0)} ms`],
  ['transfer', 'total-byte-weight', null, (v) => `${(v / 1000).toFixed(1)} KB`],
  ['benchmarkIndex', null, (lhr) => lhr.environment.benchmarkIndex, (v) => v.toFixed(0)],
];

function figures(lhr) {
  return Object.fromEntries(FIGURES.map(([name, audit, read]) => {
    const value = read ? read(lhr) : lhr.audits[audit]?.numericValue;
    return [name, typeof value === 'number' && Number.isFinite(value) ? value : null];
  }));
}

const PRESETS = [
  ['desktop', desktopConfig],
  ['mobile', undefined],
];

async function one(url, config) {
  const chrome = await chromeLauncher.launch({ chromePath, chromeFlags, logLevel: 'silent' });
  try {
    const result = await lighthouse(url, { port: chrome.port, output: 'json', logLevel: 'error', onlyCategories: ['performance'] }, config);
    if (!result) throw new Error('Lighthouse returned no result');
    return result;
  } finally {
    await chrome.kill();
  }
}

const cell = (name, v) => (v === null ? 'n/a' : FIGURES.find(([n]) => n === name)[3](v));
const row = (label, f) => `  ${label.padEnd(10)}${FIGURES.map(([name]) => cell(name, f[name]).padStart(name === 'benchmarkIndex' ? 15 : 10)).join('')}`;
const header = `  ${''.padEnd(10)}${FIGURES.map(([name]) => name.padStart(name === 'benchmarkIndex' ? 15 : 10)).join('')}`;

const started = new Date();
const loadStart = loadavg()[0];
const directBefore = directRuns();
rmSync(out, { recursive: true, force: true });
mkdirSync(out, { recursive: true });
const server = await serve(dist, 0);
const url = `http://127.0.0.1:${server.address().port}/`;
const results = Object.fromEntries(PRESETS.map(([name]) => [name, []]));
let last;
try {
  for (let i = 1; i <= runs; i++) {
    for (const [name, config] of PRESETS) {
      const t0 = Date.now();
      const { lhr, report } = await one(url, config).catch((e) => fail(`${name} run ${i} of ${runs}: ${e.message}`));
      writeFileSync(join(out, `${name}-${i}.json`), report);
      last = lhr;
      results[name].push({ lhr, seconds: (Date.now() - t0) / 1000 });
      process.stderr.write(`[bench-lighthouse] ${name} run ${i} of ${runs}: ${((Date.now() - t0) / 1000).toFixed(0)} s\n`);
    }
  }
} finally {
  server.close();
}
const directAfter = directRuns();

console.log(`\nLighthouse ${last.lighthouseVersion} on the built site (dist/, module pkg/${module}, built ${statSync(join(dist, 'index.html')).mtime.toISOString().slice(0, 16).replace('T', ' ')} UTC), ${started.toISOString().slice(0, 16).replace('T', ' ')} UTC:`);
console.log(`  ${browserVersion} headless (${chromeFlags.join(' ')}, ${chromePath}), ${cpus().length} cores, load average ${loadStart.toFixed(1)} at the start and ${loadavg()[0].toFixed(1)} at the end`);
console.log(`  performance category only; Lighthouse's default throttling, simulated (throttlingMethod ${last.configSettings.throttlingMethod}): the page loads unthrottled and the metrics are estimated from its trace for the preset's network and CPU`);
console.log(`  baseline in the same run: each run's benchmarkIndex (Lighthouse's measure of chromium's speed at that moment; higher is faster); the native direct run on kappa-c (els run --scheme direct, 40 s, writing its CSV), median of 5: ${directBefore.toFixed(0)} ms before the Lighthouse runs, ${directAfter.toFixed(0)} ms after`);
/** The median of figure `f` over the preset's runs that did not fail, or null. */
function med(name, f) {
  const values = results[name].filter(({ lhr }) => !lhr.runtimeError).map(({ lhr }) => figures(lhr)[f]).filter((v) => v !== null);
  return values.length ? median(values) : null;
}
for (const [name] of PRESETS) {
  const done = results[name].filter(({ lhr }) => !lhr.runtimeError);
  const s = results[name][0].lhr.configSettings;
  const t = s.throttling;
  console.log(`\n${name}: ${s.screenEmulation.width} × ${s.screenEmulation.height} at ${s.screenEmulation.deviceScaleFactor}x, ${t.rttMs} ms RTT, ${(t.throughputKbps / 1000).toFixed(1)} Mbit/s, CPU slowdown ${t.cpuSlowdownMultiplier}x; median of ${done.length} run${done.length === 1 ? '' : 's'}${done.length < runs ? ` (${runs - done.length} failed)` : ''}:`);
  console.log(header);
  if (done.length) console.log(row('median', Object.fromEntries(FIGURES.map(([f]) => [f, med(name, f)]))));
  results[name].forEach(({ lhr, seconds }, i) => {
    if (lhr.runtimeError) console.log(`  run ${i + 1}: failed, ${lhr.runtimeError.code}: ${lhr.runtimeError.message}`);
    else console.log(`${row(`run ${i + 1}`, figures(lhr))}   (${seconds.toFixed(0)} s)`);
    for (const warning of lhr.runWarnings) console.log(`    warning: ${warning}`);
    // Lighthouse's own CLI warns below this index when it slows the CPU down
    // (core/gather/driver/environment.js); through the Node API it does not.
    const slowdown = lhr.configSettings.throttling.cpuSlowdownMultiplier;
    if (slowdown > 1 && lhr.environment.benchmarkIndex < 1000) console.log(`    benchmarkIndex under 1000: Lighthouse calls such a host too slow for its ${slowdown}x CPU slowdown, so this run's CPU figures are pessimistic`);
  });
}

const goal = (text, value, ok, shown) => `${text}: ${value === null ? 'n/a' : `${shown(value)}, ${ok(value) ? 'met' : 'missed'}`}`;
console.log(`\ngoals (issue 23, medians): ${[
  goal('desktop score ≥ 90', med('desktop', 'score'), (v) => v >= 90, (v) => v.toFixed(0)),
  goal('desktop TBT ≤ 150 ms', med('desktop', 'TBT'), (v) => v <= 150, (v) => `${v.toFixed(0)} ms`),
  goal('desktop CLS ≤ 0.05', med('desktop', 'CLS'), (v) => v <= 0.05, (v) => v.toFixed(3)),
  goal('mobile score ≥ 75', med('mobile', 'score'), (v) => v >= 75, (v) => v.toFixed(0)),
].join('; ')}`);
console.log(`full reports: ${out}/{desktop,mobile}-1…${runs}.json`);
if (Object.values(results).every((r) => r.every(({ lhr }) => lhr.runtimeError))) fail('every Lighthouse run failed');
