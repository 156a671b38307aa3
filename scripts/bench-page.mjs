// `npm run bench`, page half: in headless chromium, the time from a control change
// to the last plot redrawn for the default view, over 20 changes (median and
// spread), and the WASM module's size.
import { readFileSync } from 'node:fs';
import { gzipSync } from 'node:zlib';
import { start, openPage, finished, setField } from '../tests/browser/harness.mjs';

const env = await start();
try {
  const page = await openPage(env.context, env.base);
  const times = [];
  for (let i = 0; i < 20; i++) {
    const n = await page.evaluate(() => window.__els.runs);
    await setField(page, 'direct.k', String(16 + (i % 2) * 4 + i * 0.01));
    const t = await finished(page, n);
    times.push(t);
  }
  const median = (key) => times.map((t) => t[key]).sort((a, b) => a - b)[10];
  const wasm = readFileSync(new URL('../www/pkg/els_playground_bg.wasm', import.meta.url));
  console.log(`\npage, default view (kappa-c; direct, indirect, SMC), control change to last plot drawn over 20 changes:`);
  console.log(`  median ${median('totalMs').toFixed(0)} ms: ${median('debounceMs').toFixed(0)} ms input debounce, ${median('simulateMs').toFixed(0)} ms simulating in workers, ${median('drawMs').toFixed(0)} ms drawing the last time`);
  const last = times[19].schemeMs;
  console.log(`  per scheme in its worker (last change): ${Object.entries(last).map(([k, v]) => `${k} ${v.toFixed(0)} ms`).join(', ')}`);
  console.log(`WASM module: ${wasm.length} bytes, ${gzipSync(wasm, { level: 9 }).length} bytes gzipped`);
} finally {
  await env.close();
}
