// Hostile permalinks and embed parameters render as inert text or are refused with
// a message; no script runs and no markup is inserted.
import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { start, openPage, finished, setField } from './harness.mjs';

const XSS = '<img src=x onerror="window.__pwned=1">';

describe('hardening', () => {
  let env;
  before(async () => { env = await start(); });
  after(async () => { await env.close(); });

  async function visit(hash) {
    const page = await openPage(env.context);
    page.dialogs = [];
    page.on('dialog', async (d) => { page.dialogs.push(d.message()); await d.dismiss(); });
    await page.goto(`${env.base}${hash}`);
    await page.waitForFunction(() => ['done', 'invalid', 'error'].includes(document.body.dataset.state), null, { timeout: 120_000 });
    return page;
  }

  async function inert(page) {
    assert.equal(await page.evaluate(() => window.__pwned), undefined, 'no injected script ran');
    assert.deepEqual(page.dialogs, []);
    assert.equal(await page.locator('body img:not(.plot img)').count(), 0, 'no injected image element');
    assert.equal(await page.locator('#controls script, #results script, #controls svg').count(), 0);
    assert.deepEqual(page.errors, []);
  }

  test('markup in a field value is shown as text and refused', async () => {
    const page = await visit(`#plant.m1=${encodeURIComponent(XSS)}`);
    assert.equal(await page.evaluate(() => document.body.dataset.state), 'invalid');
    const error = page.locator('.field[data-path="plant.m1"] .error');
    assert.match(await error.textContent(), /is not a number/);
    assert.match(await error.textContent(), /<img src=x onerror=/, 'the markup appears as plain text');
    assert.equal(await page.locator('.field[data-path="plant.m1"] input').inputValue(), XSS);
    await inert(page);
    await page.close();
  });

  test('javascript: URLs, unknown presets and markup in lists are ignored with a message', async () => {
    const page = await visit(`#preset=${encodeURIComponent('javascript:alert(1)')}&schemes=${encodeURIComponent('direct,<script>alert(2)</script>')}&nussbaum.function=${encodeURIComponent('javascript:alert(3)')}&${encodeURIComponent('<b>x</b>')}=1`);
    assert.equal(await page.locator('#preset').inputValue(), 'kappa-c');
    assert.match(await page.locator('.field[data-path="nussbaum.function"] .error').textContent(), /choose one of zeta2_cos, zeta2_sin, exp_cos/);
    await inert(page);
    await page.close();
  });

  test('embed parameters carrying markup select nothing foreign', async () => {
    const page = await visit(`?embed=1&plots=${encodeURIComponent('tracking1,<svg onload=alert(1)>')}&controls=${encodeURIComponent('direct.k,"><img src=x onerror=alert(1)>')}`);
    assert.deepEqual(await page.locator('figure.plot').evaluateAll((fs) => fs.map((f) => f.dataset.signal)), ['tracking1']);
    await inert(page);
    await page.close();
  });

  test('very long values and malformed encodings neither hang nor break the page', async () => {
    const started = Date.now();
    const page = await visit(`#direct.k=${'9'.repeat(100_000)}&indirect.k1=%E0%A4%A&task.q0=%FF,%00&title=${'x'.repeat(5000)}`);
    assert.ok(Date.now() - started < 30_000);
    assert.equal(await page.evaluate(() => document.body.dataset.state), 'invalid');
    assert.match(await page.locator('.field[data-path="direct.k"] .error').textContent(), /must be > 0 and ≤ 1000000/);
    assert.match(await page.locator('.field[data-path="indirect.k1"] .error').textContent(), /is not a number/);
    assert.match(await page.locator('.field[data-path="task.q0"] .error').textContent(), /is not a number/);
    await inert(page);
    await page.close();
  });
  test('a very long typed value is cut, quoted short and never widens the page', async () => {
    for (const width of [1400, 390]) {
      const page = await openPage(env.context);
      await page.setViewportSize({ width, height: width === 1400 ? 1000 : 844 });
      await page.goto(env.base);
      await finished(page, 0);
      if (width === 390) await page.locator('#open-controls').click();
      await setField(page, 'direct.k', '9'.repeat(5000));
      await page.waitForFunction(() => document.body.dataset.state === 'invalid');
      const error = page.locator('.field[data-path="direct.k"] .error');
      await error.waitFor();
      const message = await error.textContent();
      assert.match(message, /^k\b.*: must be > 0 and ≤ 1000000/, message);
      assert.ok(message.length < 100, `the message quotes ${message.length} characters`);
      assert.ok((await page.locator('.field[data-path="direct.k"] input').inputValue()).length <= 200, 'the input holds at most a link value');
      const wide = await page.evaluate(() => [document.documentElement.scrollWidth, window.innerWidth]);
      assert.ok(wide[0] <= wide[1], `at ${width} px the page is ${wide[0]} px wide`);
      assert.deepEqual(page.errors, []);
      await page.close();
    }
  });
});

describe('bit-identical results in chromium', () => {
  let env;
  before(async () => { env = await start(); });
  after(async () => { await env.close(); });

  test('every preset and scheme gives the native CSV bytes in the browser', async () => {
    const { execFileSync } = await import('node:child_process');
    const { mkdtempSync, readFileSync, rmSync } = await import('node:fs');
    const { createHash } = await import('node:crypto');
    const { tmpdir } = await import('node:os');
    const { join } = await import('node:path');
    const { repo } = await import('./harness.mjs');
    const presets = ['paper-printed', 'kappa-c', 'gentle-start', 'vessel-figure-eight', 'vessel-at-rest'];
    const schemes = ['direct', 'indirect', 'smc', 'damwooc', 'iamwooc'];
    const native = {};
    const out = mkdtempSync(join(tmpdir(), 'els-chromium-bits-'));
    for (const p of presets) {
      execFileSync(join(repo, 'target/release/els'), ['run', '--config', join(repo, 'scenarios', `${p}.json`), '--out', join(out, p)]);
      for (const s of schemes) native[`${p}/${s}`] = createHash('sha256').update(readFileSync(join(out, p, `${s}.csv`))).digest('hex');
    }
    rmSync(out, { recursive: true, force: true });
    const page = await openPage(env.context, env.base);
    const scenarios = Object.fromEntries(presets.map((p) => [p, JSON.parse(readFileSync(join(repo, 'scenarios', `${p}.json`), 'utf8'))]));
    const browser = await page.evaluate(async ({ scenarios, schemes }) => {
      const m = await import('./pkg/els_playground.js');
      await m.default();
      const hex = async (text) => [...new Uint8Array(await crypto.subtle.digest('SHA-256', new TextEncoder().encode(text)))].map((b) => b.toString(16).padStart(2, '0')).join('');
      const out = {};
      for (const [p, scenario] of Object.entries(scenarios)) {
        for (const s of schemes) {
          const run = m.runScheme(scenario, s);
          out[`${p}/${s}`] = await hex(run.csv());
          run.free();
        }
      }
      return out;
    }, { scenarios, schemes });
    assert.deepEqual(browser, native);
    assert.deepEqual(page.errors, []);
    await page.close();
  });
});
