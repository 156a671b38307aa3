// Soak test of the page in headless chromium: 500 random control changes and
// preset switches in a row (runs superseding each other), then checks for zero
// console errors, a status for every enabled scheme, and the JS heap after the
// soak against the heap after the first run. `node scripts/soak.mjs [changes]`.
import { start, openPage, finished, setField } from '../tests/browser/harness.mjs';

const changes = Number(process.argv[2] ?? 500);
const BOUND_MB = 64;

function rng(seed) {
  let s = seed >>> 0;
  return () => ((s = (s * 1664525 + 1013904223) >>> 0) / 2 ** 32);
}

const env = await start();
let failed = false;
try {
  const page = await openPage(env.context, env.base);
  const cdp = await env.context.newCDPSession(page);
  const heap = async () => {
    await cdp.send('HeapProfiler.collectGarbage');
    return (await cdp.send('Runtime.getHeapUsage')).usedSize / 2 ** 20;
  };
  const first = await heap();
  const random = rng(7);
  const edits = [
    ['direct.k', () => (8 + 24 * random()).toFixed(2)],
    ['indirect.k1', () => (8 + 24 * random()).toFixed(2)],
    ['disturbance.seed', () => String(Math.floor(1000 * random()))],
    ['task.delta', () => `${(0.1 + random()).toFixed(2)},${(0.1 + random()).toFixed(2)}`],
    ['plant.m2', () => (0.5 + random()).toFixed(3)],
    ['plant.m1', () => (random() < 0.1 ? '-1' : (1 + random()).toFixed(3))], // sometimes invalid
    ['smc.A', () => (10 + 20 * random()).toFixed(1)],
  ];
  const presets = ['kappa-c', 'gentle-start', 'paper-printed'];
  const schemes = ['direct', 'indirect', 'smc', 'damwooc', 'iamwooc'];
  let invalid = 0;
  for (let i = 0; i < changes; i++) {
    const r = random();
    if (r < 0.08) {
      await page.locator('#preset').selectOption(presets[Math.floor(random() * presets.length)]);
    } else if (r < 0.2) {
      const box = page.locator(`#scheme-toggles input[value=${schemes[Math.floor(random() * schemes.length)]}]`);
      await box.setChecked(!(await box.isChecked()));
    } else {
      const [path, value] = edits[Math.floor(random() * edits.length)];
      await setField(page, path, value());
    }
    await page.waitForTimeout(Math.floor(random() * 120));
    if (i % 50 === 49) {
      const state = await page.evaluate(() => document.body.dataset.state);
      if (state === 'invalid') invalid += 1;
      process.stdout.write(`  ${i + 1} changes, state ${state}\n`);
    }
  }
  // Make the last state valid and let the last run finish.
  await page.locator('#preset').selectOption('kappa-c');
  const n = await page.evaluate(() => window.__els?.runs ?? 0);
  await finished(page, n);
  const statuses = await page.locator('#statuses li').evaluateAll((ls) => ls.map((l) => l.dataset.status ?? 'queued'));
  const enabled = await page.locator('#scheme-toggles input:checked').count();
  const last = await heap();
  console.log(`soak: ${changes} changes, ${await page.evaluate(() => window.__els.runs)} runs finished (the rest superseded), ${invalid} checkpoints with an invalid field`);
  console.log(`console errors: ${page.errors.length}`);
  console.log(`statuses: ${statuses.length} shown for ${enabled} enabled schemes: ${statuses.join(', ')}`);
  console.log(`JS heap (main thread, after GC): ${first.toFixed(1)} MB after the first run, ${last.toFixed(1)} MB after the soak (bound: first + ${BOUND_MB} MB)`);
  failed = page.errors.length > 0 || statuses.length !== enabled || statuses.some((s) => s === 'queued' || s === 'running') || last > first + BOUND_MB;
  for (const e of page.errors.slice(0, 5)) console.log(`  error: ${e}`);
} finally {
  await env.close();
}
if (failed) {
  console.log('soak FAILED');
  process.exit(1);
}
console.log('soak passed');
