// Comparing and reading runs in headless Debian chromium: pins, the hover readout,
// drag-to-zoom, the scale toggle, and legends and text sizes of the charts.
import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { start, openPage, finished, runs, setField } from './harness.mjs';

/** The `.value` texts of the metrics column whose header matches `which`. */
function column(page, which) {
  return page.locator('#metrics').evaluate((table, which) => {
    const heads = [...table.querySelectorAll('thead th')];
    const k = heads.findIndex((th) => (which.pin ? th.dataset.pinColumn === which.pin : th.textContent === which.label));
    if (k < 0) return null;
    return [...table.querySelectorAll('tbody tr')].map((tr) => tr.children[k].querySelector('.value').textContent);
  }, which);
}

/** The CSV trace of `scheme` the page exports, as columns by name. */
async function exportedTrace(page, scheme) {
  const download = page.waitForEvent('download');
  await page.locator(`[data-export="csv-${scheme}"]`).click();
  const [head, ...lines] = readFileSync(await (await download).path(), 'utf8').trim().split('\n');
  const names = head.split(',');
  const rows = lines.map((l) => l.split(',').map(Number));
  return Object.fromEntries(names.map((n, k) => [n, rows.map((r) => r[k])]));
}

/** The SVG text of the chart of `signal`, as its SVG button downloads it (the
 *  page's policy keeps scripts from fetching its blob: URLs). */
async function chartSvg(page, signal) {
  const download = page.waitForEvent('download');
  await page.locator(`figure.plot[data-signal=${signal}] button`, { hasText: 'SVG' }).click();
  return readFileSync(await (await download).path(), 'utf8');
}

/** Viewport coordinates of the fraction `f` of a chart's plotting area width, at
 *  its vertical middle, and the chart's time window and pixel scale. */
async function plotPoint(page, signal, f) {
  const figure = page.locator(`figure.plot[data-signal=${signal}]`);
  await figure.scrollIntoViewIfNeeded();
  return figure.evaluate((fig, f) => {
    const img = fig.querySelector('img');
    const box = img.getBoundingClientRect();
    const s = box.width / img.naturalWidth;
    const [left, top, right, bottom] = fig.dataset.area.split(',').map(Number);
    const [t0, t1] = fig.dataset.window.split(',').map(Number);
    return {
      x: box.left + (left + f * (right - left)) * s,
      y: box.top + ((top + bottom) / 2) * s,
      secondsPerPixel: (t1 - t0) / ((right - left) * s),
      t: t0 + f * (t1 - t0),
    };
  }, f);
}

describe('live page', () => {
  let env;
  before(async () => { env = await start(); });
  after(async () => { await env.close(); });

  test('a pin survives a control change, a preset change and a reload, and its numbers are a fresh run of the pinned scenario', async () => {
    const page = await openPage(env.context, env.base);
    const fresh = await column(page, { label: 'Direct (30)' });
    await page.locator('#pin').click();
    let n = await runs(page);
    await setField(page, 'direct.k', '30');
    await finished(page, n);
    assert.match(await page.locator('#pins li').innerText(), /pin 1: k = 16/);
    assert.deepEqual(await column(page, { pin: 'direct' }), fresh, 'the pin keeps the k = 16 run');
    assert.notDeepEqual(await column(page, { label: 'Direct (30)' }), fresh, 'the current run has k = 30');
    const delta = await page.locator('#metrics thead th[data-pin-column=direct]').innerText();
    assert.match(delta, /pin 1: k = 16/);
    // Pinned curves are dashed on the charts, with their own legend entry.
    const svg = await chartSvg(page, 'error1');
    assert.ok(svg.includes('pin 1: k = 16'), 'legend names the pin');

    // The permalink holds the pin; a new page simulates it again.
    const url = page.url();
    assert.match(url, /pin=/);
    const reloaded = await openPage(env.context, url);
    await reloaded.waitForSelector('#pins li[data-ready=true]', { timeout: 120_000 });
    assert.deepEqual(await column(reloaded, { pin: 'direct' }), fresh, 're-simulated pin = fresh run of k = 16');
    assert.match(await reloaded.locator('#pins li').innerText(), /pin 1: k = 16/);

    // The JSON export carries the pin with its metrics.
    const download = reloaded.waitForEvent('download');
    await reloaded.locator('[data-export="json"]').click();
    const json = JSON.parse(readFileSync(await (await download).path(), 'utf8'));
    assert.equal(json.pins.length, 1);
    assert.equal(json.pins[0].scenario.direct.k, 16);
    assert.equal(json.metrics.direct.iae.length, 2);
    assert.notDeepEqual(json.pins[0].metrics.direct.iae, json.metrics.direct.iae);

    // A preset change keeps the pin; removing it takes its column away.
    n = await runs(reloaded);
    await reloaded.locator('#preset').selectOption('gentle-start');
    await finished(reloaded, n);
    assert.equal(await reloaded.locator('#pins li').count(), 1);
    assert.ok(await column(reloaded, { pin: 'direct' }), 'still compared after the preset change');
    await reloaded.locator('#pins .unpin').click();
    assert.equal(await reloaded.locator('#pins li').count(), 0);
    assert.equal(await column(reloaded, { pin: 'direct' }), null);
    assert.doesNotMatch(reloaded.url(), /pin=/);
    assert.deepEqual(page.errors, []);
    assert.deepEqual(reloaded.errors, []);
    await page.close();
    await reloaded.close();
  });

  test('hovering reads every curve at that time, a drag sets the time window and a double click restores it', async () => {
    const page = await openPage(env.context, env.base);
    const trace = await exportedTrace(page, 'direct');
    const at = await plotPoint(page, 'error1', 0.3);
    await page.mouse.move(at.x, at.y);
    const readout = page.locator('figure.plot[data-signal=error1] .readout');
    await readout.waitFor({ state: 'visible' });
    const t = Number(await readout.getAttribute('data-t'));
    assert.ok(Math.abs(t - at.t) <= at.secondsPerPixel, `readout time ${t} at the pointer (${at.t} ± one pixel)`);
    const value = Number(await readout.locator('.reading[data-label="Direct (30)"]').getAttribute('data-value'));
    let k = 0;
    for (let j = 1; j < trace.t.length; j++) if (Math.abs(trace.t[j] - t) < Math.abs(trace.t[k] - t)) k = j;
    assert.equal(value, trace.e1_1[k], 'the value of the trace sample nearest the readout time');
    assert.equal(await readout.locator('.reading').count(), 3, 'one reading per curve');
    // Every chart's cursor moved to that time.
    const cursors = await page.locator('figure.plot').evaluateAll((fs) => fs.map((f) => f.querySelector('.cursor').style.left));
    assert.ok(new Set(cursors.slice(0, 2)).size === 1, `joint 1 and 2 charts share the cursor (${cursors.slice(0, 2)})`);
    assert.match(await page.locator('#cursor-time').innerText(), new RegExp(`t = ${t.toFixed(2)} s`));

    // A drag from 20 % to 50 % of the plot sets that window on every chart.
    const a = await plotPoint(page, 'torque1', 0.2);
    const b = await plotPoint(page, 'torque1', 0.5);
    await page.mouse.move(a.x, a.y);
    await page.mouse.down();
    await page.mouse.move(b.x, b.y, { steps: 5 });
    await page.mouse.up();
    await page.waitForFunction(() => !document.querySelector('figure.plot').dataset.window.startsWith('0,'));
    const windows = await page.locator('figure.plot').evaluateAll((fs) => fs.map((f) => f.dataset.window.split(',').map(Number)));
    for (const [from, to] of windows) {
      assert.ok(Math.abs(from - a.t) <= 2 * a.secondsPerPixel && Math.abs(to - b.t) <= 2 * a.secondsPerPixel, `window ${from}-${to} ≈ ${a.t}-${b.t}`);
    }
    assert.match(page.url(), /window=/);
    assert.notEqual(await page.locator('#t-from').inputValue(), '');
    const c = await plotPoint(page, 'torque1', 0.5);
    await page.mouse.dblclick(c.x, c.y);
    await page.waitForFunction(() => document.querySelector('figure.plot').dataset.window === '0,40');
    assert.doesNotMatch(page.url(), /window=/);
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('charts keep legends off the plot and text at 12 px or more', async () => {
    const page = await openPage(env.context, `${env.base}#preset=kappa-c&schemes=direct,indirect,smc,damwooc,iamwooc`);
    await page.waitForFunction(() => [...document.querySelectorAll('figure.plot')].every((f) => f.dataset.ready === '1'));
    const signals = await page.locator('figure.plot').evaluateAll((fs) => fs.map((f) => f.dataset.signal));
    assert.equal(signals.length, 9);
    for (const signal of signals) {
      const svg = await chartSvg(page, signal);
      const c = await page.locator(`figure.plot[data-signal=${signal}]`).evaluate((fig, svg) => {
        const img = fig.querySelector('img');
        const doc = new DOMParser().parseFromString(svg, 'image/svg+xml');
        const texts = [...doc.querySelectorAll('text')].map((t) => ({ text: t.textContent.trim(), y: Number(t.getAttribute('y')), size: Number(t.getAttribute('font-size')) }));
        return {
          signal: fig.dataset.signal,
          legend: fig.dataset.legend.split(',').map(Number),
          area: fig.dataset.area.split(',').map(Number),
          scale: img.getBoundingClientRect().width / img.naturalWidth,
          texts,
        };
      }, svg);
      const [ll, lt, lr, lb] = c.legend;
      const [pl, pt, pr, pb] = c.area;
      const overlap = ll < pr && lr > pl && lt < pb && lb > pt;
      assert.ok(!overlap, `${c.signal}: legend ${c.legend} is clear of the plot ${c.area}`);
      const entries = c.texts.filter((t) => ['Direct (30)', 'Indirect (41)', 'SMC [20]', 'DAMWOOC', 'IAMWOOC'].includes(t.text));
      assert.ok(entries.length >= 2, `${c.signal}: legend entries drawn`);
      for (const e of entries) assert.ok(e.y >= lt && e.y <= lb && e.y < pt, `${c.signal}: ${e.text} at y ${e.y} in the legend strip`);
      const smallest = Math.min(...c.texts.map((t) => t.size * c.scale));
      assert.ok(smallest >= 12, `${c.signal}: smallest text ${smallest.toFixed(1)} px`);
    }

    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('errors fit their curves with the off-scale bounds named, until asked to show the bounds', async () => {
    const page = await openPage(env.context, env.base);
    const error = page.locator('figure.plot[data-signal=error1]');
    assert.equal(await error.getAttribute('data-scale'), 'fit');
    const note = await chartSvg(page, 'error1');
    assert.match(note, /bounds ±1\.22 off scale/);
    assert.equal(await page.locator('figure.plot[data-signal=tracking1]').getAttribute('data-scale'), 'bounds');
    await error.locator('button.scale').click();
    await page.waitForFunction(() => document.querySelector('figure.plot[data-signal=error1]').dataset.scale === 'bounds');
    assert.match(page.url(), /scales=error1(%3A|:)bounds/);
    const shown = await chartSvg(page, 'error1');
    assert.doesNotMatch(shown, /off scale/);
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('a digital controller from the link runs, and the rate study draws every enabled scheme against the rate', async () => {
    const page = await openPage(env.context, `${env.base}#preset=kappa-c&schemes=direct,smc&sim.t_f=2&digital.ts=0.002`);
    assert.equal(await page.locator('.field[data-path="digital.ts"] input').inputValue(), '0.002');
    assert.match(await page.locator('#statuses li[data-scheme=smc]').innerText(), /ran the 2 s/);
    assert.match(await page.locator('#statuses li[data-scheme=direct]').innerText(), /stopped/, 'the direct law breaks down at 500 Hz');
    await page.locator('#rate-study').click();
    await page.waitForSelector('#rate-section[data-state=done]', { timeout: 120_000 });
    const summary = await page.locator('.rate-summary').innerText();
    assert.match(summary, /^direct: runs the horizon down to/m);
    assert.match(summary, /^smc: runs the horizon down to 100 Hz/m);
    await page.waitForFunction(() => document.querySelector('.rate-chart')?.complete && document.querySelector('.rate-chart').naturalWidth > 0);
    const download = page.waitForEvent('download');
    await page.locator('#rate-result button', { hasText: 'rates.csv' }).click();
    const csv = readFileSync(await (await download).path(), 'utf8').trim().split('\n');
    assert.equal(csv[0].split(',').slice(0, 4).join(','), 'scheme,rate_hz,ts,status');
    assert.equal(csv.length, 1 + 2 * 9, 'continuous time and 100 Hz to 20 kHz, per scheme');
    // The chart takes the page's colour scheme, and is drawn again when it changes:
    // its corner pixel once it shows the wanted scheme.
    const corner = (dark) => page.waitForFunction((dark) => {
      const img = document.querySelector('.rate-chart');
      if (!img?.complete || !img.naturalWidth) return null;
      const c = document.createElement('canvas');
      [c.width, c.height] = [img.naturalWidth, img.naturalHeight];
      const ctx = c.getContext('2d');
      ctx.drawImage(img, 0, 0);
      const pixel = [...ctx.getImageData(3, 3, 1, 1).data.slice(0, 3)];
      return (pixel[0] < 128) === dark ? pixel : null;
    }, dark, { timeout: 10_000 }).then((h) => h.jsonValue());
    assert.deepEqual(await corner(false), [255, 255, 255], 'light by default');
    await page.emulateMedia({ colorScheme: 'dark' });
    assert.deepEqual(await corner(true), [32, 34, 38], 'the dark theme\'s background');
    await page.emulateMedia({ colorScheme: 'light' });
    assert.deepEqual(page.errors, []);
    await page.close();
  });
});
