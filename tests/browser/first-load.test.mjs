// The first screen: every request until the default charts are drawn, the workers'
// too, none of them the explorer's or the rate study's scripts or the explorer's
// WASM module (they arrive after it), and the bytes those requests take
// compressed, beside the same page served uncompressed.
import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { serve } from '../../scripts/serve.mjs';
import { start, openPage, repo } from './harness.mjs';

/** Scripts and the module that are not part of the first screen. */
const LATER = [
  '/js/explorer.js', '/js/robustness.js', '/js/maps.js', '/js/rates.js', '/js/explore-worker.js',
  '/pkg/els_explorer.js', '/pkg/els_explorer_bg.wasm',
];
/** The n-link arm's module: fetched only when that plant is run, so never here. */
const NLINK = ['/pkg/els_nlink.js', '/pkg/els_nlink_bg.wasm'];

const kb = (n) => `${(n / 1000).toFixed(1)} KB`;
const total = (list) => list.reduce((sum, r) => sum + r.bytes, 0);

describe('first screen', () => {
  let env, server, base;
  // What the server answered, as { path, encoding, bytes (the body sent), at, plain
  // (whether the request accepted no encoding) }, from the start.
  const answered = [];
  before(async () => {
    env = await start();
    // A server of this test's own, so that it sees every request, the workers' too.
    server = await serve(join(repo, 'www'), 0);
    server.on('request', (req, res) => res.on('finish', () => answered.push({
      path: new URL(req.url, 'http://localhost').pathname,
      encoding: res.statusCode === 304 ? 'not modified' : res.getHeader('content-encoding') ?? 'identity',
      bytes: res.statusCode === 200 ? Number(res.getHeader('content-length')) : 0,
      at: Date.now(),
      plain: req.headers['accept-encoding'] === 'identity',
    })));
    base = `http://127.0.0.1:${server.address().port}/`;
  });
  after(async () => {
    server.close();
    await env.close();
  });

  /** Opens the page in a fresh browser context (`headers` on every request) and
   *  returns it with the answers sent before its first `els:complete`. */
  async function firstScreen(headers = {}) {
    const context = await env.context.browser().newContext({ viewport: { width: 1400, height: 1000 }, extraHTTPHeaders: headers });
    const since = Date.now();
    const page = await openPage(context, base);
    const drawnAt = await page.evaluate(() => {
      const m = performance.getEntriesByName('els:complete')[0];
      return performance.timeOrigin + m.startTime + m.duration;
    });
    // Only this context's requests: another page may still be fetching meanwhile.
    const plain = headers['accept-encoding'] === 'identity';
    return { context, page, first: answered.filter((r) => r.at >= since && r.at <= drawnAt && r.plain === plain) };
  }

  test('requests no explorer or rate-study script or module, compressed; the explorer arrives after it and works', async () => {
    const { context, page, first } = await firstScreen();
    const paths = first.map((r) => r.path);
    for (const script of LATER) assert.ok(!paths.includes(script), `the first screen requests ${script}: ${paths.join(', ')}`);
    assert.ok(paths.includes('/pkg/els_playground_bg.wasm') && paths.includes('/js/worker.js'), paths.join(', '));
    for (const r of first) if (r.bytes) assert.notEqual(r.encoding, 'identity', `${r.path} came uncompressed`);

    // The same page served uncompressed: a client that accepts no encoding.
    const plain = await firstScreen({ 'accept-encoding': 'identity' });
    for (const r of plain.first) if (r.bytes) assert.equal(r.encoding, 'identity', r.path);
    const module = (list) => total(list.filter((r) => r.path.endsWith('.wasm')));
    const encodings = [...new Set(first.filter((r) => r.bytes).map((r) => r.encoding))].join(', ');
    console.log(`first screen: ${first.length} requests, ${kb(total(first))} compressed (${encodings}; the module ${kb(module(first))}), `
      + `against ${plain.first.length} requests, ${kb(total(plain.first))} served uncompressed (the module ${kb(module(plain.first))}) in the same run`);
    for (const r of first) console.log(`  ${r.path} ${r.encoding} ${r.bytes} B`);
    assert.ok(total(first) < total(plain.first) / 2);
    await plain.context.close();

    // After the first screen the explorer's and rate study's scripts and the
    // explorer's module come on their own, and the ensemble panel works (its
    // members run in the explorer's workers).
    await page.waitForFunction(() => ['ens-section', 'map-section', 'rate-section'].every((id) => !document.getElementById(id).inert));
    await page.fill('#ens-seeds', '2');
    await page.click('#ens-run');
    await page.waitForFunction(() => document.getElementById('ens-section').dataset.state === 'done', null, { timeout: 120_000 });
    assert.match(await page.locator('#ens-state').innerText(), /^Done: 6 runs/);
    for (const path of LATER) assert.ok(answered.some((r) => r.path === path && !r.plain), `${path} was not loaded after the first screen`);
    for (const path of NLINK) assert.ok(!answered.some((r) => r.path === path), `${path} was loaded for the two-link arm`);
    assert.deepEqual(page.errors, []);
    await context.close();
  });
});
