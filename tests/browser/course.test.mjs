// The page as a student meets it, in headless Debian chromium: statuses and messages
// in words, ↺ to the preset's value, out-of-date charts while an input is invalid,
// errors announced once typing pauses, and an empty scheme selection said in words.
import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { start, openPage, finished, runs, setField, artifacts } from './harness.mjs';

describe('course-ready page', () => {
  let env;
  before(async () => { env = await start(); });
  after(async () => { await env.close(); });

  test('statuses are plain words and timings sit on their own line', async () => {
    const page = await openPage(env.context, env.base);
    const statuses = await page.locator('#statuses li').allInnerTexts();
    assert.deepEqual(statuses, ['Direct (30): ran the 40 s', 'Indirect (41): ran the 40 s', 'SMC [20]: ran the 40 s']);
    assert.equal(await page.locator('#run-state').innerText(), 'Up to date.');
    assert.match(await page.locator('#timing').innerText(), /^3 scheme\(s\) simulated, drawn in \d+ ms\.$/);
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('↺ returns a field to the preset\'s value and says which', async () => {
    const page = await openPage(env.context, env.base);
    const field = page.locator('.field[data-path="task.kappa_d"]');
    await field.evaluate((f) => { f.closest('details').open = true; });
    const reset = field.locator('button.reset');
    assert.equal(await reset.getAttribute('title'), 'Reset κ_d, bound on |q_d| to the value of the preset kappa-c: 0,0');
    const n = await runs(page);
    await setField(page, 'task.kappa_d', '0.5,0.5');
    await finished(page, n);
    assert.match(page.url(), /task\.kappa_d=/);
    const m = await runs(page);
    await reset.click();
    await finished(page, m);
    assert.deepEqual(await field.locator('input').evaluateAll((xs) => xs.map((x) => x.value)), ['0', '0'], 'the preset\'s 0,0, not the paper\'s 1,1');
    assert.doesNotMatch(page.url(), /task\.kappa_d=/);
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('while an input is invalid the charts are dimmed and marked out of date, and the message names the field by its label', async () => {
    const page = await openPage(env.context, env.base);
    await setField(page, 'plant.m2', '-2');
    await page.waitForFunction(() => document.body.dataset.state === 'invalid');
    assert.match(await page.locator('#run-state').innerText(), /^Charts out of date: m2, mass of link 2 = -2: must be > 0/);
    assert.equal(await page.locator('#plots').evaluate((p) => getComputedStyle(p).opacity), '0.35');
    assert.doesNotMatch(await page.locator('.field[data-path="plant.m2"] .error').innerText(), /plant\.m2/);
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('input errors are announced once, after typing pauses', async () => {
    const page = await openPage(env.context, env.base);
    const input = page.locator('.field[data-path="direct.k"] input');
    await input.evaluate((x) => { x.closest('details').open = true; });
    await input.fill('');
    await input.pressSequentially('abc', { delay: 60 });
    await page.waitForTimeout(300);
    assert.equal(await page.locator('#announce').textContent(), '', 'nothing said while typing');
    await page.waitForFunction(() => document.querySelector('#announce').textContent !== '');
    const said = await page.locator('#announce').textContent();
    assert.equal(said.match(/is not a number/g).length, 1, `said once: ${said}`);
    assert.equal(await page.locator('.field[data-path="direct.k"] .error').getAttribute('role'), null, 'no alert per keystroke');
    await page.close();
  });

  test('with every scheme unticked the charts say so instead of drawing empty axes', async () => {
    const page = await openPage(env.context, env.base);
    for (const name of ['direct', 'indirect', 'smc']) {
      const n = await runs(page);
      await page.locator(`#scheme-toggles input[value=${name}]`).uncheck();
      await finished(page, n);
    }
    assert.equal(await page.locator('figure.plot').count(), 0);
    assert.match(await page.locator('#plots .empty').innerText(), /No scheme is selected/);
    assert.match(await page.locator('#run-state').innerText(), /No scheme is selected/);
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('each scheme toggle explains its law on focus and hover, and the screen reader reads it with the box', async () => {
    const page = await openPage(env.context, env.base);
    const box = page.locator('#scheme-toggles input[value=damwooc]');
    const explain = page.locator('#explain-damwooc');
    assert.equal(await explain.isVisible(), false);
    // Keyboard focus shows it (a click's focus does not, so it never hides the toggles).
    await page.locator('#scheme-toggles input[value=smc]').focus();
    await page.keyboard.press('Tab');
    assert.equal(await page.evaluate(() => document.activeElement.value), 'damwooc');
    assert.equal(await explain.isVisible(), true);
    assert.match(await explain.innerText(), /without output constraint/);
    assert.equal(await box.getAttribute('aria-describedby'), 'explain-damwooc');
    await page.locator('#scheme-toggles label', { hasText: 'Direct (30)' }).hover();
    assert.match(await page.locator('#explain-direct').innerText(), /eqs\. \(30\)-\(33\)/);
    assert.equal(await page.locator('#explain-direct').isVisible(), true);
    await page.close();
  });

  test('on a 390 × 844 phone the first chart and the toggles share the first screen, targets are 24 px, the fields open over the charts', async () => {
    const phone = await env.context.newPage();
    phone.errors = [];
    phone.on('pageerror', (e) => phone.errors.push(e.message));
    await phone.setViewportSize({ width: 390, height: 844 });
    await phone.goto(env.base);
    await finished(phone, 0);
    const box = (sel) => phone.locator(sel).first().boundingBox();
    const chart = await box('figure.plot');
    const toggles = await box('#scheme-toggles');
    assert.ok(toggles.y + toggles.height <= 844, `toggles end at ${toggles.y + toggles.height}`);
    assert.ok(chart.y + 200 <= 844, `the first chart starts at ${chart.y}`);
    // Every control a finger can reach is at least 24 px each way.
    const small = await phone.evaluate(() => [...document.querySelectorAll('button, select, input, .scheme-toggle, summary')]
      .filter((e) => e.offsetParent !== null && !e.closest('.scheme-toggle input') && e.type !== 'checkbox')
      .map((e) => ({ e: e.id || e.textContent.trim().slice(0, 20) || e.tagName, r: e.getBoundingClientRect() }))
      .filter(({ r }) => r.width < 24 || r.height < 24)
      .map(({ e, r }) => `${e} ${Math.round(r.width)}×${Math.round(r.height)}`));
    assert.deepEqual(small, []);
    // The metrics table stacks instead of scrolling sideways.
    const wrap = await phone.locator('.table-wrap').evaluate((w) => [w.scrollWidth, w.clientWidth]);
    assert.ok(wrap[0] <= wrap[1], `metrics ${wrap[0]} px wide in ${wrap[1]}`);
    // The preset note is one line until "more".
    const note = phone.locator('#preset-note');
    const closed = (await note.boundingBox()).height;
    await note.locator('button.more').click();
    assert.ok((await note.boundingBox()).height > 2 * closed, 'more opens the note');
    // The fields open as a sheet over the lower half, the first chart above it.
    await phone.locator('#open-controls').click();
    const sheet = await box('#sheet');
    const field = await box('#sheet details[open] .field input');
    const chartNow = await box('figure.plot');
    assert.ok(sheet.y >= 844 / 2 - 1 && field.y >= sheet.y && field.y + field.height <= 844, 'a field in the sheet');
    assert.ok(chartNow.y >= -1 && chartNow.y + 150 <= sheet.y, `the first chart (at ${chartNow.y}) stays above the sheet (at ${sheet.y})`);
    await phone.screenshot({ path: join(artifacts, 'phone-sheet.png') });
    await phone.locator('#close-controls').click();
    assert.equal(await phone.locator('#sheet').isVisible(), false);
    assert.deepEqual(phone.errors, []);
    await phone.close();
  });

  test('the embed API end to end from a parent on another origin: set, run, state, events, malformed messages, origins, locked fields', async () => {
    const other = env.base.replace('127.0.0.1', 'localhost');
    const parent = await env.context.newPage();
    await parent.goto(`${other}docs/`).catch(() => {});
    const frameUrl = (extra) => `${env.base}?embed=1&preset=kappa-c&schemes=direct&controls=direct.k&locked=task.kappa_c&sim.t_f=2${extra}`;
    await parent.evaluate((src) => {
      window.events = [];
      window.addEventListener('message', (e) => { if (e.data?.type) window.events.push({ origin: e.origin, ...e.data }); });
      const frame = document.createElement('iframe');
      frame.src = src;
      frame.width = '900';
      frame.height = '600';
      document.body.append(frame);
      window.frame = frame;
      window.send = (m) => frame.contentWindow.postMessage(m, new URL(src).origin);
    }, frameUrl(''));
    const waitFor = (type, after = 0) => parent.waitForFunction(([t, n]) => window.events.slice(n).find((e) => e.type === t), [type, after], { timeout: 120_000 }).then((h) => h.jsonValue());
    const ready = await waitFor('els-playground:ready');
    assert.equal(ready.origin, new URL(env.base).origin);
    assert.ok(ready.fields.includes('direct.k'));
    await waitFor('els-playground:run-finished');
    const count = () => parent.evaluate(() => window.events.length);
    let n = await count();
    await parent.evaluate(() => window.send({ type: 'els-playground:set', fields: { 'direct.k': 5 } }));
    assert.deepEqual((await waitFor('els-playground:run-started', n)).schemes, ['direct']);
    const finished = await waitFor('els-playground:run-finished', n);
    assert.equal(finished.statuses.direct, 'ran the 2 s');
    assert.equal(finished.metrics.direct.iae.length, 2);
    n = await count();
    await parent.evaluate(() => window.send({ type: 'els-playground:get-state', id: 7 }));
    const state = await waitFor('els-playground:state', n);
    assert.equal(state.id, 7);
    assert.deepEqual(state.changed, { 'direct.k': '5', 'sim.t_f': '2' });
    assert.equal(state.scenario.direct.k, 5);
    assert.deepEqual(state.metrics.direct.iae, finished.metrics.direct.iae);
    // Malformed requests get error events; strings (LMS messages) are ignored.
    n = await count();
    await parent.evaluate(() => { window.send('hello'); window.send(42); window.send({ type: 'els-playground:explode' }); window.send({ type: 'els-playground:set', fields: { 'plant.bogus': 1 } }); });
    await parent.waitForFunction((k) => window.events.slice(k).filter((e) => e.type === 'els-playground:error').length >= 3, n);
    const errors = await parent.evaluate((k) => window.events.slice(k).filter((e) => e.type === 'els-playground:error').map((e) => e.message), n);
    assert.match(errors[0], /a request is an object/);
    assert.match(errors[1], /unknown request "els-playground:explode"/);
    assert.match(errors[2], /unknown field "plant\.bogus"/);
    // A locked field is shown read-only.
    const frame = parent.frames().find((f) => f.url().startsWith(env.base));
    assert.equal(await frame.locator('.field[data-path="task.kappa_c"] input').first().isDisabled(), true);
    assert.equal(await frame.locator('.field[data-path="direct.k"] input').isDisabled(), false);
    // With origin= naming another origin, this parent's requests are refused.
    n = await count();
    await parent.evaluate((src) => { window.frame.src = src; }, frameUrl('&origin=https://course.example.org'));
    await parent.waitForFunction(() => window.frame.contentDocument === null);
    await parent.waitForTimeout(1500);
    await parent.evaluate(() => window.send({ type: 'els-playground:run' }));
    const refused = await waitFor('els-playground:error', n);
    assert.match(refused.message, /not accepted: origin= allows https:\/\/course\.example\.org/);
    await parent.close();
  });

  test('the example course page drives the playground through the API', async () => {
    const page = await openPage(env.context);
    await page.goto(`${env.base}examples/course.html`);
    await page.waitForFunction(() => /Ready/.test(document.getElementById('exercise-state').textContent), null, { timeout: 120_000 });
    await page.locator('button[data-k="5"]').click();
    await page.waitForFunction(() => document.querySelectorAll('#results tr').length === 1, null, { timeout: 120_000 });
    await page.locator('button[data-k="50"]').click();
    await page.waitForFunction(() => document.querySelectorAll('#results tr').length === 2, null, { timeout: 120_000 });
    const rows = await page.locator('#results tr').allInnerTexts();
    assert.match(rows[0], /^5\tran the 40 s\t/);
    assert.match(rows[1], /^50\tran the 40 s\t/);
    assert.notEqual(rows[0].split('\t')[2], rows[1].split('\t')[2], 'k changes the IAE');
    await page.screenshot({ path: join(artifacts, 'course-page.png'), fullPage: true });
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('a preset switch that drops changed fields says so, and Back brings them back', async () => {
    const page = await openPage(env.context, env.base);
    let n = await runs(page);
    await setField(page, 'direct.k', '30');
    await finished(page, n);
    n = await runs(page);
    await page.locator('#preset').selectOption('gentle-start');
    await finished(page, n);
    assert.match(await page.locator('#run-state').innerText(), /1 changed field\(s\) were dropped with the switch to gentle-start; the browser's Back button brings them back/);
    assert.doesNotMatch(page.url(), /direct\.k=/);
    n = await runs(page);
    await page.goBack();
    await finished(page, n);
    assert.equal(await page.locator('#preset').inputValue(), 'kappa-c');
    assert.equal(await page.locator('.field[data-path="direct.k"] input').inputValue(), '30');
    assert.match(page.url(), /direct\.k=30/);
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('a chart\'s text alternative comes from its run, and its data table holds the trace at the table\'s times', async () => {
    const page = await openPage(env.context, `${env.base}#preset=kappa-c&schemes=direct`);
    const alt = () => page.locator('figure.plot[data-signal=error1] img').getAttribute('alt');
    const before = await alt();
    assert.match(before, /^Tracking error e1,1 of joint 1, bounds ±κ = ±1\.220\. Direct \(30\): from 0\.2000 at 0 s to -?\d\.\d{4} at 40\.0000 s, lowest -?\d\.\d{4} at [\d.]+ s, highest 0\.2000 at 0 s\.$/);
    const n = await runs(page);
    await setField(page, 'direct.k', '40');
    await finished(page, n);
    assert.notEqual(await alt(), before, 'the alternative follows the run');
    // The data table: every row is the trace's sample nearest the row's time.
    const download = page.waitForEvent('download');
    await page.locator('[data-export="csv-direct"]').click();
    const [head, ...lines] = readFileSync(await (await download).path(), 'utf8').trim().split('\n');
    const names = head.split(',');
    const trace = lines.map((l) => l.split(',').map(Number));
    const [ti, ei] = [names.indexOf('t'), names.indexOf('e1_1')];
    assert.equal(await page.locator('figure.plot[data-signal=error1] figcaption').innerText().then((t) => t.includes('Tracking error')), false, 'the caption does not repeat the title');
    await page.locator('figure.plot[data-signal=error1] details.data summary').click();
    await page.waitForSelector('figure.plot[data-signal=error1] details.data tbody tr');
    const rows = await page.locator('figure.plot[data-signal=error1] details.data tbody tr').evaluateAll((trs) => trs.map((tr) => [...tr.children].map((c) => c.dataset.value)));
    assert.equal(rows.length, 21);
    for (const [t, v] of rows.map((r) => r.map(Number))) {
      let k = 0;
      for (let j = 1; j < trace.length; j++) if (Math.abs(trace[j][ti] - t) < Math.abs(trace[k][ti] - t)) k = j;
      assert.equal(v, trace[k][ei], `e1,1 at t = ${t}`);
    }
    // A skip link, first in the tab order, leads past the controls to the charts.
    await page.evaluate(() => { document.body.tabIndex = -1; document.body.focus(); document.body.removeAttribute('tabindex'); });
    await page.keyboard.press('Tab');
    assert.equal(await page.evaluate(() => document.activeElement.textContent), 'Skip to the charts');
    await page.keyboard.press('Enter');
    assert.equal(await page.evaluate(() => document.activeElement.id), 'plots');
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('the vessel view fades and crosses out a stopped run, as the arm view does', async () => {
    const page = await openPage(env.context, `${env.base}#preset=vessel-at-rest&schemes=direct,smc&sim.t_f=3`);
    assert.match(await page.locator('#statuses li[data-scheme=direct]').innerText(), /stopped at 1\.33 s/);
    assert.match(await page.locator('#statuses li[data-scheme=smc]').innerText(), /ran the 3 s/);
    // The strongest alpha among the pixels of each scheme's colour on the canvas
    // (cleared to transparent, so a faded hull keeps its colour at a lower alpha).
    const strongest = () => page.locator('#arm-canvas').evaluate((canvas) => {
      const data = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data;
      const colours = { direct: [11, 117, 188], smc: [23, 162, 113] };
      const out = { direct: 0, smc: 0 };
      for (let p = 0; p < data.length; p += 4) {
        for (const [name, [r, g, b]] of Object.entries(colours)) {
          if (Math.abs(data[p] - r) < 12 && Math.abs(data[p + 1] - g) < 12 && Math.abs(data[p + 2] - b) < 12) out[name] = Math.max(out[name], data[p + 3]);
        }
      }
      return out;
    });
    // At 0.9 s (the hulls start together, SMC's on top) both are drawn in full.
    await page.locator('#scrubber').fill('300');
    assert.deepEqual(await strongest(), { direct: 255, smc: 255 }, 'before the stop both hulls are drawn in full');
    await page.locator('#scrubber').fill('1000');
    const end = await strongest();
    assert.equal(end.smc, 255, 'the running scheme in full');
    assert.ok(end.direct > 0 && end.direct < 180, `the stopped hull faded (alpha ${end.direct})`);
    assert.match(await page.locator('#arm-legend [data-scheme=direct]').innerText(), /Direct \(30\) \(stopped at 1\.328 s, ×\)/);
    await page.locator('#arm-section').screenshot({ path: join(artifacts, 'vessel-stopped.png') });
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('each legend entry explains itself on hover, keyboard focus and tap, from a hotspot over its text in the chart', async () => {
    const page = await openPage(env.context, env.base);
    const figure = page.locator('figure.plot[data-signal=tracking1]');
    await page.waitForFunction(() => document.querySelector('figure.plot[data-signal=tracking1]')?.dataset.ready === '1');
    const spot = (label) => figure.locator(`.legend-spot[data-label="${label}"]`);
    assert.deepEqual(await figure.locator('.legend-spot').evaluateAll((bs) => bs.map((b) => b.dataset.label)), ['q1_d', 'Direct (30)', 'Indirect (41)', 'SMC [20]']);
    // Each hotspot lies over its entry's text as the SVG draws it, and is named by it.
    const download = page.waitForEvent('download');
    await figure.locator('figcaption button', { hasText: 'SVG' }).click();
    const svg = readFileSync(await (await download).path(), 'utf8');
    const misplaced = await figure.evaluate((fig, svg) => {
      const img = fig.querySelector('img');
      const box = img.getBoundingClientRect();
      const s = box.width / img.naturalWidth;
      const texts = [...new DOMParser().parseFromString(svg, 'image/svg+xml').querySelectorAll('text')];
      return [...fig.querySelectorAll('.legend-spot')].flatMap((b) => {
        const text = texts.find((t) => t.textContent.trim() === b.dataset.label);
        const r = b.getBoundingClientRect();
        const x = box.left + (Number(text.getAttribute('x')) + 4) * s;
        const y = box.top + Number(text.getAttribute('y')) * s;
        const inside = x >= r.left && x <= r.right && y >= r.top && y <= r.bottom && r.width >= 24 && r.height >= 24;
        return inside && b.textContent === b.dataset.label ? [] : [`${b.dataset.label}: ${[r.left, r.top, r.width, r.height].map(Math.round)} and its text at ${Math.round(x)},${Math.round(y)}`];
      });
    }, svg);
    assert.deepEqual(misplaced, []);
    const tip = async (label) => page.locator(`#${await spot(label).getAttribute('aria-describedby')}`);
    const direct = await tip('Direct (30)');
    assert.equal(await direct.isVisible(), false);
    // Hover.
    await spot('Direct (30)').hover();
    assert.equal(await direct.isVisible(), true);
    assert.match(await direct.innerText(), /^Direct \(30\): The paper's direct neuroadaptive law, eqs\. \(30\)-\(33\)/);
    await page.mouse.move(5, 5);
    assert.equal(await direct.isVisible(), false);
    // Keyboard focus, from one entry to the next.
    await spot('q1_d').focus();
    await page.keyboard.press('Tab');
    assert.equal(await page.evaluate(() => document.activeElement.dataset.label), 'Direct (30)');
    assert.equal(await direct.isVisible(), true);
    assert.match(await (await tip('q1_d')).textContent(), /reference q1_d: where joint 1 should be/);
    await page.keyboard.press('Escape');
    // A tap (a click) opens it and keeps it open away from the pointer; a second closes it.
    const smc = await tip('SMC [20]');
    await spot('SMC [20]').click();
    await page.mouse.move(5, 5);
    assert.equal(await smc.isVisible(), true);
    assert.match(await smc.innerText(), /sliding/);
    await spot('SMC [20]').click();
    await page.mouse.move(5, 5);
    assert.equal(await smc.isVisible(), false);
    // The note on bounds off the axis says what it is; a click on an entry is no drag.
    const note = page.locator('figure.plot[data-signal=error1] .legend-spot', { hasText: 'off scale' });
    assert.match(await page.locator(`#${await note.getAttribute('aria-describedby')}`).textContent(), /arrows at the plot's right edge.*Show bounds/);
    assert.equal(await page.evaluate(() => location.hash.includes('window=')), false);
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('under each chart a line says what to look for, from the run\'s own numbers, after each run and over the time window', async () => {
    const page = await openPage(env.context, `${env.base}#preset=kappa-c&sim.t_f=8`);
    const look = (signal, scheme) => page.locator(`figure.plot[data-signal=${signal}]${scheme ? `[data-scheme=${scheme}]` : ''} .look`).innerText();
    const lines = await page.locator('figure.plot .look').allInnerTexts();
    assert.equal(lines.length, 9);
    for (const l of lines) assert.match(l, /^What to look for: \S/);
    assert.match(await look('error1'), /^What to look for: Bound κ = 1\.22 rad\. Largest \|e1,1\|: Direct \(30\) 0\.2 rad, Indirect \(41\) 0\.2 rad and SMC \[20\] 0\.2 rad \(all inside, at least 1\.02 rad below κ\)\. In the last quarter of the window \(from 6 s\) \|e1,1\| stays below [\d.e-]+ rad for Direct \(30\), [\d.e-]+ rad for Indirect \(41\) and [\d.e-]+ rad for SMC \[20\]\.$/);
    // Under `auto` SMC is its sliding solution: no chattering, and where to see it.
    assert.match(await look('torque1'), /No chattering: .* SMC \[20\] is drawn as its sliding solution, .* set the sampling period T_s to 1 ms to see it\./);
    assert.match(await look('tracking2'), /Every curve stays inside ±κ_c = ±1\.22 rad; .* the gap to q2_d stays below/);
    assert.match(await look('theta'), /^What to look for: Over the window Direct \(30\)'s Θ̂ from 0 to [\d.]+/);
    // The SMC's end error, read off the trace it exports.
    const download = page.waitForEvent('download');
    await page.locator('[data-export="csv-smc"]').click();
    const [head, ...rows] = readFileSync(await (await download).path(), 'utf8').trim().split('\n');
    const [ti, ei] = ['t', 'e1_1'].map((c) => head.split(',').indexOf(c));
    const end = Math.max(...rows.map((r) => r.split(',').map(Number)).filter((r) => r[ti] >= 6).map((r) => Math.abs(r[ei])));
    const said = Number((await look('error1')).match(/([\d.e-]+) rad for SMC \[20\]\.$/)[1]);
    assert.ok(Math.abs(said - end) <= 0.01 * end, `SMC's end error ${said} against the trace's ${end}`);
    // A new run, then a time window: the line follows.
    const before = await look('error1');
    let n = await runs(page);
    await setField(page, 'direct.k', '40');
    await finished(page, n);
    assert.notEqual(await look('error1'), before);
    await page.locator('#t-from').fill('0');
    await page.locator('#t-to').fill('2');
    await page.locator('#t-to').press('Enter');
    await page.waitForFunction(() => /from 1\.5 s/.test(document.querySelector('figure.plot[data-signal=error1] .look').textContent));
    // Side by side: each chart's line speaks of its own scheme.
    await page.locator('input[name=view][value=side]').check();
    assert.match(await look('error1', 'smc'), /^What to look for: Bound κ = 1\.22 rad\. Largest \|e1,1\|: SMC \[20\] [\d.]+ rad \(inside/);
    assert.doesNotMatch(await look('error1', 'smc'), /Direct/);
    // A stopped run is named, with when and why.
    n = await runs(page);
    await page.locator('#preset').selectOption('paper-printed');
    await finished(page, n);
    assert.match(await look('error1', 'direct'), /Direct \(30\) stopped at 0\.\d+ s: joint \d reached its error bound\.$/);
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('the vessel\'s lines name its own degrees of freedom and units', async () => {
    const page = await openPage(env.context, `${env.base}#preset=vessel-figure-eight&schemes=direct,indirect&sim.t_f=4`);
    const look = (signal) => page.locator(`figure.plot[data-signal=${signal}] .look`).innerText();
    assert.match(await look('tracking3'), /^What to look for: Every curve stays inside ±κ_c = ±3 rad; .* the gap to ψ_d stays below [\d.e-]+ rad for Direct \(30\) and [\d.e-]+ rad for Indirect \(41\)\.$/);
    assert.match(await look('error1'), /Bound κ = 0\.5 m\. Largest \|e1,x\|: /);
    assert.match(await look('torque1'), /^What to look for: Limits ±τ_m = ±5 N: /);
    assert.match(await look('torque3'), /Limits ±τ_m = ±2\.5 N·m: /);
    await page.screenshot({ path: join(artifacts, 'vessel-look-for.png'), fullPage: true });
    assert.deepEqual(page.errors, []);
    await page.close();
  });
});
