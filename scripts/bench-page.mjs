// `npm run bench`, page half: in headless chromium, the page's own User Timing
// measures (`els:first-feedback`, from the change to the first charts drawn with new
// data, and `els:complete`, to the last scheme drawn) for the default view, over 20
// changes of a control that one scheme reads (the direct law's k: the other two runs
// are reused) and 20 of one that every scheme reads (the arm's m2: all three
// simulate), with the number of cores the page saw, and the WASM module's size;
// then the robustness explorer's goals: a 100-run ensemble of the direct scheme on
// kappa-c against 2 × (100 × one run / workers), and a 32 × 32 status map of the
// direct scheme on gentle-start (10 s): the time to its first full coarse picture.
import { readFileSync } from 'node:fs';
import { gzipSync } from 'node:zlib';
import { start, openPage, finished, setField } from '../tests/browser/harness.mjs';

/** Records the page's main-thread tasks over 50 ms (Long Tasks API) and its layout
 *  shifts, from its first script on: `window.__elsLong` and `window.__elsShift`. */
function watchMainThread(context) {
  return context.addInitScript(() => {
    window.__elsLong = [];
    window.__elsShift = 0;
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) window.__elsLong.push(e.duration);
    }).observe({ type: 'longtask', buffered: true });
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) if (!e.hadRecentInput) window.__elsShift += e.value;
    }).observe({ type: 'layout-shift', buffered: true });
  });
}

/** The longest main-thread task so far (0 when none took over 50 ms), and the count
 *  of those over 50 ms; the list starts over. */
const longTasks = (page) => page.evaluate(() => {
  const tasks = window.__elsLong.splice(0);
  return { longest: Math.max(0, ...tasks), over: tasks.length };
});

async function changes(page, path, value) {
  const times = [];
  for (let i = 0; i < 20; i++) {
    const n = await page.evaluate(() => window.__els.runs);
    await longTasks(page);
    await setField(page, path, String(value(i)));
    const run = await finished(page, n);
    const measured = await page.evaluate(() => Object.fromEntries(['els:first-feedback', 'els:complete'].map((name) => [name, performance.getEntriesByName(name).at(-1).duration])));
    const { longest, over } = await longTasks(page);
    times.push({ ...run, firstMs: measured['els:first-feedback'], completeMs: measured['els:complete'], longest, over });
  }
  const median = (key) => times.map((t) => t[key]).sort((a, b) => a - b)[10];
  const last = times[19];
  console.log(`  ${path} (${last.reused.length ? `reused: ${last.reused.join(', ')}` : 'nothing reused'}): els:first-feedback median ${median('firstMs').toFixed(0)} ms, els:complete median ${median('completeMs').toFixed(0)} ms (= ${median('startMs').toFixed(0)} ms to start + ${median('simulateMs').toFixed(0)} ms simulating in workers + ${median('drawMs').toFixed(0)} ms drawing the last time)`);
  console.log(`    per scheme simulated, in its worker (last change): ${Object.entries(last.schemeMs).map(([k, v]) => `${k} ${v.toFixed(0)} ms`).join(', ')}`);
  const worst = Math.max(...times.map((t) => t.longest));
  console.log(`    longest main-thread task per change: median ${median('longest').toFixed(0)} ms, worst ${worst.toFixed(0)} ms (goal ≤ 50 ms: ${worst <= 50 ? 'met' : 'missed'}); changes with a task over 50 ms: ${times.filter((t) => t.over > 0).length} of 20`);
}

/** Opening the page to the three default schemes drawn: from navigation start to
 *  the end of the first `els:complete`, median of 5 fresh pages. */
async function opening(context, url) {
  const times = [];
  const longest = [];
  const shifts = [];
  for (let i = 0; i < 5; i++) {
    const page = await openPage(context, url);
    times.push(await page.evaluate(() => {
      const done = performance.getEntriesByName('els:complete')[0];
      return done.startTime + done.duration;
    }));
    longest.push((await longTasks(page)).longest);
    shifts.push(await page.evaluate(() => window.__elsShift));
    await page.close();
  }
  const mid = (list) => [...list].sort((a, b) => a - b)[2];
  const all = (list, digits = 0) => list.map((t) => t.toFixed(digits)).join(', ');
  console.log(`  opening the page to the three default schemes drawn: median ${mid(times).toFixed(0)} ms of 5 (${all(times)})`);
  console.log(`    longest main-thread task while opening: median ${mid(longest).toFixed(0)} ms (${all(longest)}; goal ≤ 50 ms); layout shift ${all(shifts, 3)} (goal ≤ 0.05)`);
}

/** The explorer's goals, each on a fresh page. */
async function explorer(context, base) {
  let page = await openPage(context, `${base}#preset=kappa-c&schemes=direct`);
  // One warm run of the direct scheme in a worker: the same cost as a member's.
  const n = await page.evaluate(() => window.__els.runs);
  await setField(page, 'direct.k', '16.000001');
  const one = (await finished(page, n)).schemeMs.direct;
  const workers = await page.evaluate(() => Math.min(navigator.hardwareConcurrency || 2, 5));
  await setField(page, 'direct.k', '16');
  await finished(page, n + 1);
  await page.fill('#ens-seeds', '100');
  await page.click('#ens-run');
  await page.waitForFunction(() => document.getElementById('ens-section').dataset.state === 'done', null, { timeout: 600_000 });
  const ensemble = await page.evaluate(() => window.__elsEnsemble);
  const bound = (2 * 100 * one) / workers;
  console.log(`\nrobustness explorer, ${workers} workers:`);
  console.log(`  100-run ensemble of direct on kappa-c (40 s): ${ensemble.ms.toFixed(0)} ms; goal ≤ 2 × 100 × ${one.toFixed(0)} ms (one run) / ${workers} = ${bound.toFixed(0)} ms: ${ensemble.ms <= bound ? 'met' : 'missed'}`);
  await page.close();
  page = await openPage(context, `${base}#preset=gentle-start&schemes=direct&map=vary%3Dtask.q0%5B0%5D%3D0.0125%3A0.2%3A32%3Alog%3Bvary%3Ddirect.k%3D4%3A64%3A32%3Alog%3Bscheme%3Ddirect%3Bmetric%3Dstatus%3Bseeds%3D1`);
  await page.waitForFunction(() => document.getElementById('map-section').dataset.state === 'done', null, { timeout: 900_000 });
  const map = await page.evaluate(() => window.__elsMap);
  const [first, second] = map.pictures;
  console.log(`  32 × 32 status map of direct on gentle-start (10 s): first cell drawn ${map.firstCell.toFixed(0)} ms; first full picture (${first.cells} cells) ${first.ms.toFixed(0)} ms (goal ≤ 1000 ms: ${first.ms <= 1000 ? 'met' : 'missed'}), the next (${second.cells} cells) ${second.ms.toFixed(0)} ms; all 1024 cells ${(map.ms / 1000).toFixed(1)} s`);
  await page.close();
}

const env = await start();
await watchMainThread(env.context);
try {
  await opening(env.context, env.base);
  const page = await openPage(env.context, env.base);
  const cores = await page.evaluate(() => navigator.hardwareConcurrency);
  console.log(`\npage, default view (kappa-c; direct, indirect, SMC), ${cores} cores seen by the page, median of 20 changes:`);
  await changes(page, 'direct.k', (i) => 16 + (i % 2) * 4 + i * 0.01);
  await changes(page, 'plant.m2', (i) => 0.8 + (i % 2) * 0.02 + i * 0.001);
  await explorer(env.context, env.base);
  for (const [name, what] of [['els_playground', 'the first screen'], ['els_explorer', 'the explorer'], ['els_nlink', 'the n-link arm']]) {
    const wasm = readFileSync(new URL(`../www/pkg/${name}_bg.wasm`, import.meta.url));
    console.log(`WASM module of ${what} (${name}): ${wasm.length} bytes, ${gzipSync(wasm, { level: 9 }).length} bytes gzipped`);
  }
} finally {
  await env.close();
}
