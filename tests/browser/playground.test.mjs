// The playground end to end in headless Debian chromium.
import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { start, openPage, finished, runs, metricsText, setField, colourCounts, artifacts, repo } from './harness.mjs';

const COLOURS = { direct: '#0b75bc', indirect: '#bb5227', smc: '#17a271', damwooc: '#d06a9f', iamwooc: '#b88600' };
const NUSSBAUM_ONLY = ['theta', 'zeta', 'nzeta'];

describe('playground', () => {
  let env;
  before(async () => { env = await start(); });
  after(async () => { await env.close(); });

  test('loads with no console error, runs the default and draws every plot in each scheme colour', async () => {
    const page = await openPage(env.context, env.base);
    assert.equal(await page.locator('#preset').inputValue(), 'kappa-c');
    const enabled = await page.locator('#scheme-toggles input:checked').evaluateAll((xs) => xs.map((x) => x.value));
    assert.deepEqual(enabled, ['direct', 'indirect', 'smc']);
    const signals = await page.locator('figure.plot').evaluateAll((fs) => fs.map((f) => f.dataset.signal));
    assert.equal(signals.length, 9);
    await page.waitForFunction(() => [...document.querySelectorAll('figure.plot')].every((f) => f.dataset.ready === '1'));
    for (const signal of signals) {
      const schemes = NUSSBAUM_ONLY.includes(signal) ? ['direct', 'indirect'] : enabled;
      const counts = await colourCounts(page, `figure.plot[data-signal="${signal}"]`, schemes.map((s) => COLOURS[s]));
      counts.forEach((n, k) => assert.ok(n > 25, `${signal}: ${schemes[k]} has ${n} pixels of its colour`));
    }
    const statuses = await page.locator('#statuses li').allInnerTexts();
    assert.deepEqual(statuses.length, 3);
    for (const s of statuses) assert.match(s, /ran the 40 s/);
    const table = await metricsText(page);
    assert.match(table, /IAE e1,1/);
    assert.match(table, /\[0\.782\]/, 'paper numbers beside ours');
    await page.screenshot({ path: join(artifacts, 'default-view.png'), fullPage: true });
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('toggling a scheme and changing a gain re-run and change the metrics table', async () => {
    const page = await openPage(env.context, env.base);
    const before = await metricsText(page);
    let n = await runs(page);
    await page.locator('#scheme-toggles input[value=damwooc]').check();
    const toggled = await finished(page, n);
    // Only the new scheme is simulated; the three shown already are reused.
    assert.deepEqual(Object.keys(toggled.schemeMs), ['damwooc']);
    assert.deepEqual(toggled.reused, ['direct', 'indirect', 'smc']);
    const withDamwooc = await metricsText(page);
    assert.notEqual(withDamwooc, before);
    assert.match(withDamwooc, /DAMWOOC/);
    assert.equal(await page.locator('#statuses li').count(), 4);
    n = await runs(page);
    await setField(page, 'direct.k', '25');
    const timing = await finished(page, n);
    assert.notEqual(await metricsText(page), withDamwooc);
    assert.match(page.url(), /direct\.k=25/);
    // A direct gain reaches the direct law and its unconstrained variant only.
    assert.deepEqual(Object.keys(timing.schemeMs).sort(), ['damwooc', 'direct']);
    assert.deepEqual(timing.reused, ['indirect', 'smc']);
    n = await runs(page);
    await setField(page, 'plant.m2', '0.85');
    const shared = await finished(page, n);
    assert.deepEqual(Object.keys(shared.schemeMs).sort(), ['damwooc', 'direct', 'indirect', 'smc']);
    assert.deepEqual(shared.reused, []);
    console.log(`# control change to last plot drawn: ${Math.round(timing.totalMs)} ms (simulate ${Math.round(timing.simulateMs)} ms, draw ${Math.round(timing.drawMs)} ms)`);
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('an invalid value shows a message next to the field and starts no run', async () => {
    const page = await openPage(env.context, env.base);
    const n = await runs(page);
    await setField(page, 'plant.m1', '-1');
    const error = page.locator('.field[data-path="plant.m1"] .error');
    await error.waitFor({ state: 'visible' });
    assert.match(await error.innerText(), /^m1[^.]* = -1: must be > 0 and ≤ 100 kg/);
    await setField(page, 'direct.k', 'abc');
    assert.match(await page.locator('.field[data-path="direct.k"] .error').innerText(), /"abc" is not a number/);
    await page.waitForTimeout(800);
    assert.equal(await runs(page), n, 'no run started');
    assert.equal(await page.evaluate(() => document.body.dataset.state), 'invalid');
    // A rule between fields, checked by the WASM module, lands next to its field too.
    // (Broken before the other two are mended, so that no valid scenario, whose runs
    // the page would reuse at once, passes by on the way.)
    await setField(page, 'task.kappa_d', '0,1.5');
    await setField(page, 'plant.m1', '1.6');
    await setField(page, 'direct.k', '16');
    const relation = page.locator('.field[data-path="task.kappa_c"] .error');
    await relation.waitFor({ state: 'visible' });
    assert.match(await relation.innerText(), /“κ_c, output bound \|q\| < κ_c” \(joint 2\) = 1\.22 is not allowed: must be > “κ_d, bound on \|q_d\|” \(joint 2\)/);
    assert.equal(await runs(page), n);
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('a permalink opened in a new page reproduces the same metrics', async () => {
    const page = await openPage(env.context, env.base);
    const n = await runs(page);
    await page.locator('#scheme-toggles input[value=iamwooc]').check();
    await setField(page, 'indirect.k1', '12');
    await setField(page, 'disturbance.seed', '7');
    await finished(page, n);
    const table = await metricsText(page);
    const link = page.url();
    const again = await openPage(env.context, link);
    assert.equal(await metricsText(again), table);
    assert.equal(await again.locator('.field[data-path="indirect.k1"] input').inputValue(), '12');
    assert.deepEqual([...page.errors, ...again.errors], []);
    await page.close();
    await again.close();
  });

  test('paper-printed shows why direct and indirect break down', async () => {
    const page = await openPage(env.context, env.base);
    const n = await runs(page);
    await page.locator('#preset').selectOption('paper-printed');
    await finished(page, n);
    const note = page.locator('#preset-note');
    assert.match(await note.innerText(), /break down within about 0\.2 s/);
    assert.equal(await note.locator('a').getAttribute('href'), 'docs/reproduction.md');
    assert.match(await page.locator('#statuses li[data-scheme=direct]').innerText(), /stopped at 0\.\d+ s: joint \d reached its error bound/);
    // At the end of the run the stopped arms are marked, not drawn as if still moving.
    const frame = () => page.locator('#arm-canvas').evaluate((c) => c.toDataURL());
    await page.locator('#scrubber').fill('0');
    const start = await frame();
    await page.locator('#scrubber').fill('1000');
    assert.notEqual(await frame(), start);
    assert.match(await page.locator('#arm-legend [data-scheme=direct]').innerText(), /Direct \(30\) \(stopped at 0\.\d+ s, ×\)/);
    assert.equal(await page.locator('#arm-legend [data-scheme=smc]').innerText(), 'SMC [20]');
    await page.locator('#arm-section').screenshot({ path: join(artifacts, 'arm-stopped.png') });
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('embed mode shows only what the parameters ask and reports its height', async () => {
    const url = `${env.base}?embed=1&plots=tracking1,metrics&controls=direct.k`;
    const page = await openPage(env.context, url);
    assert.equal(await page.locator('header.chrome').isVisible(), false);
    assert.deepEqual(await page.locator('figure.plot').evaluateAll((fs) => fs.map((f) => f.dataset.signal)), ['tracking1']);
    assert.equal(await page.locator('#arm-section').isVisible(), false);
    assert.equal(await page.locator('#metrics-section').isVisible(), true);
    const visibleFields = await page.locator('.field').evaluateAll((fs) => fs.filter((f) => f.offsetParent !== null).map((f) => f.dataset.path));
    assert.deepEqual(visibleFields, ['direct.k']);
    await page.screenshot({ path: join(artifacts, 'embed-view.png'), fullPage: true });
    // In an iframe, the page tells its parent how tall it is.
    const parent = await env.context.newPage();
    await parent.goto(`${env.base}docs/`).catch(() => {});
    const height = await parent.evaluate((src) => new Promise((resolve) => {
      // The first report comes before the run; wait for the one after the plots are in.
      window.addEventListener('message', (e) => {
        if (e.data?.type === 'els-playground:height' && e.data.height > 300) resolve(e.data.height);
      });
      const frame = document.createElement('iframe');
      frame.src = src;
      frame.width = '800';
      document.body.append(frame);
    }), url);
    assert.ok(height > 300, `reported height ${height}`);
    assert.deepEqual(page.errors, []);
    await page.close();
    await parent.close();
  });

  test('an embed reports a height that shrinks when its content does', async () => {
    const parent = await env.context.newPage();
    await parent.setViewportSize({ width: 1600, height: 1000 });
    await parent.goto(`${env.base}docs/`).catch(() => {});
    const url = `${env.base}?embed=1&plots=tracking1,tracking2,error1,error2&controls=direct.k`;
    // A course page that sizes the iframe to every reported height.
    await parent.evaluate((src) => {
      window.heights = [];
      const frame = document.createElement('iframe');
      window.addEventListener('message', (e) => {
        if (e.data?.type !== 'els-playground:height') return;
        window.heights.push(e.data.height);
        frame.height = String(e.data.height);
      });
      frame.src = src;
      frame.width = '800';
      document.body.append(frame);
      window.frame = frame;
    }, url);
    const settle = () => parent.waitForFunction(() => {
      const h = window.heights;
      const doc = window.frame.contentDocument;
      return doc?.body?.dataset.state === 'done' && doc.querySelectorAll('figure.plot[data-ready="1"]').length === 4
        && h.length > 0 && h.at(-1) === Math.ceil(doc.body.getBoundingClientRect().height);
    }, null, { timeout: 120_000 });
    await settle();
    const narrow = await parent.evaluate(() => window.heights.at(-1));
    // Wider, the charts pair up and the content is about half as tall.
    await parent.evaluate(() => { window.frame.width = '1500'; });
    await parent.waitForFunction((h) => window.heights.at(-1) < h * 0.8, narrow, { timeout: 30_000 });
    await settle();
    const wide = await parent.evaluate(() => window.heights.at(-1));
    assert.ok(wide < narrow * 0.8, `height shrank from ${narrow} to ${wide}`);
    await parent.close();
  });

  test('CSV and JSON exports download with the right content, bit-identical to the native CLI', async () => {
    const page = await openPage(env.context, env.base);
    const csvDownload = page.waitForEvent('download');
    await page.locator('[data-export="csv-direct"]').click();
    const csvFile = await (await csvDownload).path();
    const csv = readFileSync(csvFile, 'utf8');
    const out = mkdtempSync(join(tmpdir(), 'els-native-'));
    const shown = ['direct', 'indirect', 'smc'];
    execFileSync(join(repo, 'target/release/els'), ['run', '--config', join(repo, 'scenarios/kappa-c.json'), ...shown.flatMap((s) => ['--scheme', s]), '--out', out]);
    assert.ok(csv === readFileSync(join(out, 'direct.csv'), 'utf8'), 'Chromium CSV equals native CSV byte for byte');
    const jsonDownload = page.waitForEvent('download');
    await page.locator('[data-export="json"]').click();
    const text = readFileSync(await (await jsonDownload).path(), 'utf8');
    const json = JSON.parse(text);
    assert.deepEqual(json.scenario.task.kappa_d, [0, 0]);
    assert.deepEqual(Object.keys(json.metrics), shown);
    assert.equal(json.metrics.direct.status, 'ok');
    // The export's metrics are metrics.json byte for byte, indented one level.
    const native = readFileSync(join(out, 'metrics.json'), 'utf8');
    assert.ok(text.includes(`\n  "metrics": ${native.replaceAll('\n', '\n  ')},\n`), 'the export\'s metrics equal native metrics.json byte for byte');
    const svgDownload = page.waitForEvent('download');
    await page.locator('figure.plot[data-signal=error1] button', { hasText: 'SVG' }).click();
    assert.match(readFileSync(await (await svgDownload).path(), 'utf8'), /^<svg/);
    const pngDownload = page.waitForEvent('download');
    await page.locator('figure.plot[data-signal=error1] button', { hasText: 'PNG' }).click();
    assert.deepEqual([...readFileSync(await (await pngDownload).path()).subarray(1, 4)], [0x50, 0x4e, 0x47]);
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('a link\'s warnings stay after the first run until dismissed or a change', async () => {
    for (const [link, warning, says] of [['?foo=bar', '#link-warning', /foo/], ['?preset=nonsense', '#link-warning', /preset=nonsense/], ['?window=abc', '#window-error', /Time window: the start "abc"/]]) {
      const page = await openPage(env.context, `${env.base}${link}`);
      assert.equal(await page.locator('#run-state').innerText(), 'Up to date.');
      assert.ok(await page.locator(warning).isVisible(), `${link}: the warning is shown after the first run`);
      assert.match(await page.locator(warning).innerText(), says);
      if (link === '?window=abc') {
        assert.equal(await page.locator('#t-from').inputValue(), 'abc');
        await page.locator('#t-full').click();
        assert.equal(await page.locator(warning).isVisible(), false, 'a readable window clears its message');
      } else if (link === '?foo=bar') {
        await page.locator('#link-warning-close').click();
        assert.equal(await page.locator(warning).isVisible(), false, 'dismissed');
      } else {
        await setField(page, 'direct.k', '20');
        assert.equal(await page.locator(warning).isVisible(), false, 'a change clears it');
      }
      assert.deepEqual(page.errors, []);
      await page.close();
    }
  });

  test('the side-by-side view draws one column per scheme on the same axes', async () => {
    const page = await openPage(env.context, `${env.base}#preset=kappa-c&schemes=direct,smc&view=side`);
    const figures = await page.locator('figure.plot').evaluateAll((fs) => fs.map((f) => `${f.dataset.signal}/${f.dataset.scheme}`));
    assert.equal(figures.length, 18, 'nine signals × two schemes');
    assert.ok(figures.includes('torque1/smc') && figures.includes('torque1/direct'));
    await page.waitForFunction(() => [...document.querySelectorAll('figure.plot')].every((f) => f.dataset.ready === '1'));
    const [smcInSmc] = await colourCounts(page, 'figure.plot[data-signal=torque1][data-scheme=smc]', [COLOURS.smc]);
    const [directInSmc] = await colourCounts(page, 'figure.plot[data-signal=torque1][data-scheme=smc]', [COLOURS.direct]);
    assert.ok(smcInSmc > 25 && directInSmc === 0, `one scheme per column (${smcInSmc}, ${directInSmc})`);
    // A time window narrows every chart, and lives in the permalink.
    await page.locator('#t-to').fill('0.5');
    await page.locator('#t-to').dispatchEvent('change');
    await page.waitForFunction(() => document.querySelector('figure.plot')?.dataset.window === '0,0.5');
    assert.match(page.url(), /window=0%2C0\.5|window=0,0\.5/);
    await page.locator('#t-full').click();
    await page.locator('input[name=view][value=overlay]').check();
    assert.equal(await page.locator('figure.plot').count(), 9);
    assert.match(page.url(), /schemes=direct%2Csmc|schemes=direct,smc/);
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('a failure to load the WASM module is shown on the page as text', async () => {
    const page = await env.context.newPage();
    await page.route('**/els_playground_bg.wasm', (route) => route.fulfill({ status: 404, body: 'gone' }));
    await page.goto(env.base);
    const fatal = page.locator('#fatal');
    await fatal.waitFor({ state: 'visible' });
    assert.match(await fatal.innerText(), /The simulator \(WebAssembly\) failed to load: .*404/);
    await page.unroute('**/els_playground_bg.wasm');
    await page.close();
  });

  test('every curve has 3:1 contrast against its chart background, in the light and the dark theme', async () => {
    const lin = (v) => { const c = v / 255; return c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4; };
    const luminance = (hex) => { const [r, g, b] = [1, 3, 5].map((i) => lin(parseInt(hex.slice(i, i + 2), 16))); return 0.2126 * r + 0.7152 * g + 0.0722 * b; };
    const contrast = (a, b) => { const [hi, lo] = [luminance(a), luminance(b)].sort((x, y) => y - x); return (hi + 0.05) / (lo + 0.05); };
    for (const colorScheme of ['light', 'dark']) {
      const page = await env.context.newPage();
      page.errors = [];
      page.on('console', (m) => { if (m.type() === 'error') page.errors.push(m.text()); });
      await page.emulateMedia({ colorScheme });
      await page.goto(`${env.base}#preset=kappa-c&schemes=direct,indirect,smc,damwooc,iamwooc&sim.t_f=2`);
      await finished(page, 0);
      await page.waitForFunction(() => [...document.querySelectorAll('figure.plot')].every((f) => f.dataset.ready === '1'));
      // The colours the page draws with, as the module gives them, and the chart as
      // the page shows it (its SVG button downloads the picture's own blob).
      const colours = await page.evaluate(async () => {
        const module = await import(new URL('pkg/els_playground.js', location.href));
        return module.schemes().map((s) => s.color.toLowerCase());
      });
      const download = page.waitForEvent('download');
      await page.locator('figure.plot[data-signal=tracking1] button', { hasText: 'SVG' }).click();
      const svg = readFileSync(await (await download).path(), 'utf8');
      const background = svg.match(/<rect[^>]*fill="(#[0-9A-Fa-f]{6})"/)[1].toLowerCase();
      assert.equal(background, colorScheme === 'dark' ? '#202226' : '#ffffff', 'the chart background');
      const strokes = new Set([...svg.matchAll(/<polyline[^>]*stroke="(#[0-9A-Fa-f]{6})"/g)].map((m) => m[1].toLowerCase()));
      assert.equal(colours.length, 5);
      for (const c of colours) assert.ok(strokes.has(c), `${colorScheme}: a curve in ${c} (curves: ${[...strokes]})`);
      for (const c of strokes) {
        const ratio = contrast(c, background);
        assert.ok(ratio >= 3, `${colorScheme}: ${c} on ${background} is ${ratio.toFixed(2)}:1, under 3:1`);
      }
      assert.deepEqual(page.errors, []);
      await page.close();
    }
  });

  test('a phone-width screen and the dark theme lay out and draw', async () => {
    const phone = await env.context.newPage();
    phone.errors = [];
    phone.on('console', (m) => { if (m.type() === 'error') phone.errors.push(m.text()); });
    await phone.setViewportSize({ width: 390, height: 844 });
    await phone.emulateMedia({ colorScheme: 'dark' });
    await phone.goto(env.base);
    await finished(phone, 0);
    const overflow = await phone.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
    assert.ok(overflow <= 0, `no horizontal scrolling (${overflow} px too wide)`);
    const bg = await phone.evaluate(() => getComputedStyle(document.body).backgroundColor);
    assert.equal(bg, 'rgb(22, 23, 26)', 'dark background');
    await phone.screenshot({ path: join(artifacts, 'phone-dark.png'), fullPage: false });
    assert.deepEqual(phone.errors, []);
    await phone.close();
  });

  test('the arm animation moves with the scrubber and when played', async () => {
    const page = await openPage(env.context, env.base);
    const frame = () => page.locator('#arm-canvas').evaluate((c) => c.toDataURL());
    const cursor = () => page.locator('figure.plot .cursor').first().evaluate((c) => c.style.left);
    const first = await frame();
    const left0 = await cursor();
    await page.locator('#scrubber').fill('500');
    assert.notEqual(await frame(), first, 'the scrubber moves the arm');
    assert.notEqual(await cursor(), left0, 'and the time cursor on the plots');
    assert.match(await page.locator('#cursor-time').innerText(), /t = 20\.00 s/);
    const before = await frame();
    await page.locator('#play').click();
    await page.waitForTimeout(600);
    assert.notEqual(await frame(), before, 'playing moves the arm');
    await page.locator('#play').click();
    assert.deepEqual(page.errors, []);
    await page.close();
  });
});

describe('plants', () => {
  let env;
  before(async () => { env = await start(); });
  after(async () => { await env.close(); });

  test('the plant selector switches to the vessel: its fields, presets, charts per degree of freedom and a top view', async () => {
    const page = await openPage(env.context, env.base);
    const armFrame = await page.locator('#arm-canvas').evaluate((c) => c.toDataURL());
    const n = await runs(page);
    await page.locator('#plant').selectOption('vessel');
    await finished(page, n);
    assert.equal(await page.locator('#preset').inputValue(), 'vessel-figure-eight');
    assert.deepEqual(await page.locator('#preset option').evaluateAll((os) => os.map((o) => o.value)), ['vessel-figure-eight', 'vessel-at-rest']);
    assert.equal(await page.locator('.field[data-path="plant.m1"]').count(), 0, 'no arm field');
    assert.equal(await page.locator('.field[data-path="plant.Iz"]').count(), 1, 'the vessel\'s fields');
    assert.equal(await page.locator('.field[data-path="task.q0"] input[type=text]').count(), 3, 'three degrees of freedom');
    // Every field the module lists for the plant has its control, and nothing else does.
    const listed = await page.evaluate(async () => (await import('./pkg/els_playground.js')).fields('vessel').map((f) => f.path));
    const shown = await page.locator('.field').evaluateAll((fs) => fs.map((f) => f.dataset.path));
    assert.deepEqual(shown, listed);
    const signals = await page.locator('figure.plot').evaluateAll((fs) => fs.map((f) => f.dataset.signal));
    assert.deepEqual(signals, ['tracking1', 'tracking2', 'tracking3', 'error1', 'error2', 'error3', 'torque1', 'torque2', 'torque3', 'theta', 'zeta', 'nzeta']);
    assert.match(await page.locator('figure.plot[data-signal=tracking3] img').getAttribute('alt'), /^Heading: ψ and ψ_d/);
    assert.match(await metricsText(page), /IAE e1,x \[m·s\]/);
    assert.doesNotMatch(await metricsText(page), /\[0\.782\]/, 'the paper\'s Table 1 is about the arm');
    for (const s of ['direct', 'indirect', 'smc']) {
      assert.match(await page.locator(`#statuses li[data-scheme=${s}]`).innerText(), /ran the 60 s/);
    }
    // The top view moves with the cursor.
    const first = await page.locator('#arm-canvas').evaluate((c) => c.toDataURL());
    assert.notEqual(first, armFrame, 'the vessel is drawn instead of the arm');
    await page.locator('#scrubber').fill('500');
    assert.notEqual(await page.locator('#arm-canvas').evaluate((c) => c.toDataURL()), first);
    assert.match(page.url(), /plant=vessel/);
    await page.screenshot({ path: join(artifacts, 'vessel-view.png'), fullPage: true });
    // A changed vessel field survives a reload from the permalink.
    const m = await runs(page);
    await setField(page, 'direct.k', '12');
    await finished(page, m);
    const table = await metricsText(page);
    const again = await openPage(env.context, page.url());
    assert.equal(await again.locator('#plant').inputValue(), 'vessel');
    assert.equal(await metricsText(again), table);
    // `plant=vessel` alone opens the vessel's first preset; an arm field there is ignored.
    const bare = await openPage(env.context, `${env.base}#plant=vessel&plant.m1=2`);
    assert.equal(await bare.locator('#preset').inputValue(), 'vessel-figure-eight');
    assert.doesNotMatch(bare.url(), /plant\.m1/, 'the arm field is dropped from the link');
    assert.deepEqual([...page.errors, ...again.errors, ...bare.errors], []);
    await page.close();
    await again.close();
    await bare.close();
  });

  test('an arm of six links: its runs on the n-link module, charts named joint 1 to joint 6, the chain drawn', async () => {
    const page = await openPage(env.context, env.base);
    const armFrame = await page.locator('#arm-canvas').evaluate((c) => c.toDataURL());
    const n = await runs(page);
    await page.locator('#plant').selectOption('nlink_arm_6');
    await finished(page, n);
    assert.equal(await page.locator('#preset').inputValue(), 'nlink-6');
    assert.equal(await page.locator('.field[data-path="plant.m"] input[type=text]').count(), 6, 'a mass per link');
    assert.equal(await page.locator('.field[data-path="task.q0"] input[type=text]').count(), 6, 'six degrees of freedom');
    const signals = await page.locator('figure.plot').evaluateAll((fs) => fs.map((f) => f.dataset.signal));
    assert.deepEqual(signals.filter((s) => s.startsWith('tracking')), [1, 2, 3, 4, 5, 6].map((i) => `tracking${i}`));
    for (const i of [1, 6]) {
      assert.match(await page.locator(`figure.plot[data-signal=tracking${i}] img`).getAttribute('alt'), new RegExp(`^Joint ${i}: q${i} and q${i}_d`));
    }
    assert.match(await metricsText(page), /IAE e1,6 \[rad·s\]/);
    for (const s of ['direct', 'indirect', 'smc']) {
      assert.match(await page.locator(`#statuses li[data-scheme=${s}]`).innerText(), /ran the 40 s/);
    }
    // The n-link module was fetched for these runs.
    const fetched = await page.evaluate(() => performance.getEntriesByType('resource').map((r) => r.name));
    assert.ok(fetched.some((u) => /els_nlink_bg[.\w]*\.wasm$/.test(u)), 'the n-link module ran them');
    // The chain is drawn and moves with the cursor.
    const first = await page.locator('#arm-canvas').evaluate((c) => c.toDataURL());
    assert.notEqual(first, armFrame, 'six links are drawn instead of two');
    await page.locator('#scrubber').fill('500');
    assert.notEqual(await page.locator('#arm-canvas').evaluate((c) => c.toDataURL()), first);
    // Back on the two-link arm, the first screen's module runs again.
    const m = await runs(page);
    await page.locator('#plant').selectOption('two_link_arm');
    await finished(page, m);
    for (const s of ['direct', 'indirect', 'smc']) {
      assert.match(await page.locator(`#statuses li[data-scheme=${s}]`).innerText(), /ran the 40 s/);
    }
    await page.screenshot({ path: join(artifacts, 'nlink-view.png'), fullPage: true });
    assert.deepEqual(page.errors, []);
    await page.close();
  });
});

describe('streaming', () => {
  let env;
  before(async () => { env = await start(); });
  after(async () => { await env.close(); });

  test('a change draws partial curves before the runs end, and the metrics say they are partial', async () => {
    const page = await openPage(env.context, env.base);
    const n = await runs(page);
    await setField(page, 'plant.m2', '0.85');
    // SMC's run takes the longest: its curve and the others' are drawn while it goes on.
    // Checked in one go in the page: the runs may end right after.
    await page.waitForFunction(() => document.body.dataset.state === 'running'
      && document.querySelector('#metrics-section').dataset.partial === 'true'
      && /Partial/.test(document.querySelector('#metrics-note').textContent)
      && document.querySelectorAll('figure.plot').length > 0, null, { timeout: 60_000 });
    await finished(page, n);
    assert.equal(await page.locator('#metrics-section').getAttribute('data-partial'), 'false');
    assert.equal(await page.locator('#metrics-note').innerText(), '');
    // The page marks its timings: first feedback comes before the whole redraw.
    const [first, complete] = await page.evaluate(() => ['els:first-feedback', 'els:complete'].map((n) => performance.getEntriesByName(n).at(-1)?.duration));
    assert.ok(first > 0 && complete > 0 && first <= complete, `first ${first} ms, complete ${complete} ms`);
    assert.deepEqual(page.errors, []);
    await page.close();
  });
});
