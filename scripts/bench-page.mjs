// `npm run bench`, page half: in headless chromium, the time from a control change
// to the last plot redrawn for the default view, over 20 changes of a control that
// one scheme reads (the direct law's k: the other two runs are reused) and 20 of one
// that every scheme reads (the arm's m2: all three simulate), and the WASM module's
// size.
import { readFileSync } from 'node:fs';
import { gzipSync } from 'node:zlib';
import { start, openPage, finished, setField } from '../tests/browser/harness.mjs';

async function changes(page, path, value) {
  const times = [];
  for (let i = 0; i < 20; i++) {
    const n = await page.evaluate(() => window.__els.runs);
    await setField(page, path, String(value(i)));
    times.push(await finished(page, n));
  }
  const median = (key) => times.map((t) => t[key]).sort((a, b) => a - b)[10];
  const last = times[19];
  console.log(`  ${path} (${last.reused.length ? `reused: ${last.reused.join(', ')}` : 'nothing reused'}): median ${median('totalMs').toFixed(0)} ms = ${median('debounceMs').toFixed(0)} ms input debounce + ${median('simulateMs').toFixed(0)} ms simulating in workers + ${median('drawMs').toFixed(0)} ms drawing the last time`);
  console.log(`    per scheme simulated, in its worker (last change): ${Object.entries(last.schemeMs).map(([k, v]) => `${k} ${v.toFixed(0)} ms`).join(', ')}`);
}

const env = await start();
try {
  const page = await openPage(env.context, env.base);
  console.log('\npage, default view (kappa-c; direct, indirect, SMC), control change to last plot drawn, median of 20 changes:');
  await changes(page, 'direct.k', (i) => 16 + (i % 2) * 4 + i * 0.01);
  await changes(page, 'plant.m2', (i) => 0.8 + (i % 2) * 0.02 + i * 0.001);
  const wasm = readFileSync(new URL('../www/pkg/els_playground_bg.wasm', import.meta.url));
  console.log(`WASM module: ${wasm.length} bytes, ${gzipSync(wasm, { level: 9 }).length} bytes gzipped`);
} finally {
  await env.close();
}
