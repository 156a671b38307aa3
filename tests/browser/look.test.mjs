// What a student sees first, at 1400 × 1000 and on a 390 × 844 phone: a preset note
// that leads with one plain sentence, the first chart above the fold, the current
// run's results together before the explorers, touch targets of at least 24 × 24
// CSS px that never overlap, a preset menu whose entries fit, and a page that does
// not move while it opens (cumulative layout shift ≤ 0.05); and the vessel's page:
// whole values, rounded hints, a hull that shows on a path of its real shape.
import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { start, finished } from './harness.mjs';

const DESKTOP = { width: 1400, height: 1000 };
const PHONE = { width: 390, height: 844 };

describe('first screen', () => {
  let env;
  before(async () => { env = await start(); });
  after(async () => { await env.close(); });

  /** Opens the default page at `viewport`, its layout shifts recorded from before
   *  the first paint, and waits for the default charts. */
  async function open(viewport, query = '') {
    const page = await env.context.newPage();
    page.errors = [];
    page.on('console', (m) => { if (m.type() === 'error') page.errors.push(m.text()); });
    page.on('pageerror', (e) => page.errors.push(e.message));
    await page.setViewportSize(viewport);
    await page.addInitScript(() => {
      window.shifts = [];
      new PerformanceObserver((list) => {
        for (const e of list.getEntries()) {
          if (!e.hadRecentInput) {
            window.shifts.push({ value: e.value, moved: e.sources.map((s) => s.node?.id || s.node?.className || s.node?.nodeName || '?') });
          }
        }
      }).observe({ type: 'layout-shift', buffered: true });
    });
    await page.goto(env.base + query);
    await finished(page, 0);
    await page.waitForFunction(() => [...document.querySelectorAll('figure.plot')].every((f) => f.dataset.ready === '1'));
    return page;
  }

  const layoutShift = async (page) => {
    const shifts = await page.evaluate(() => window.shifts);
    return { total: shifts.reduce((sum, s) => sum + s.value, 0), shifts };
  };

  // 1350 × 940 is Lighthouse's desktop: there the downloads, which appear with the
  // first run, once pushed the toolbar's last row onto a new line.
  for (const [name, viewport] of [['1400 × 1000', DESKTOP], ['1350 × 940', { width: 1350, height: 940 }], ['390 × 844', PHONE]]) {
    test(`at ${name} nothing moves while the page opens and draws the default charts`, async () => {
      const page = await open(viewport);
      const { total, shifts } = await layoutShift(page);
      console.log(`layout shift at ${name}: ${total.toFixed(4)}`, JSON.stringify(shifts));
      assert.ok(total <= 0.05, `cumulative layout shift ${total.toFixed(3)}: ${JSON.stringify(shifts)}`);
      assert.deepEqual(page.errors, []);
      await page.close();
    });
  }

  test('at 1400 × 1000 the note leads with one plain sentence, the rest behind "more", and the first chart is above the fold', async () => {
    const page = await open(DESKTOP);
    const note = page.locator('#preset-note');
    const lead = await note.locator('.note-lead').innerText();
    // One sentence, not the preset's whole note, and none of its symbols.
    assert.match(lead, /\.$/);
    assert.equal(lead.split(/\. /).length, 1, `one sentence: ${lead}`);
    assert.doesNotMatch(lead, /κ_d|ψ\(0\)|ROS2/);
    const more = note.locator('button.more');
    assert.equal(await more.getAttribute('aria-expanded'), 'false');
    assert.equal(await note.locator('.note-text').isVisible(), false);
    const closed = (await note.boundingBox()).height;
    assert.ok(closed < 90, `the closed note is ${closed} px high`);
    const top = (await page.locator('figure.plot').first().boundingBox()).y;
    assert.ok(top < 600, `the first chart starts at y = ${top}`);
    await more.click();
    assert.equal(await more.getAttribute('aria-expanded'), 'true');
    assert.match(await note.locator('.note-text').innerText(), /ROS2/);
    // A lesson's panel first (hidden without one), the current run's results
    // together, the explorers after them.
    const order = await page.locator('#results > section, #results > #plots').evaluateAll((xs) => xs.map((x) => x.id));
    assert.deepEqual(order, ['lesson', 'plots', 'arm-section', 'metrics-section', 'ens-section', 'map-section', 'rate-section', 'claims-section']);
    // The numbers in the scheme labels are explained on first sight, and the metrics
    // heading names nothing the page does not ship.
    assert.match(await page.locator('#controls .key').innerText(), /\(n\) is the paper's equation n, \[n\] its reference n/);
    assert.match(await page.locator('#scheme-toggles label').first().innerText(), /\(\d+\)/);
    assert.doesNotMatch(await page.locator('#metrics-section h2').innerText(), /spec|§/);
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('on a 390 × 844 phone every target of the first screen is at least 24 × 24 px and none overlaps another', async () => {
    const page = await open(PHONE);
    const targets = await page.evaluate(() => [...document.querySelectorAll('button, a[href], input, select, summary')]
      .map((e) => ({ name: e.id || e.dataset.label || e.textContent.trim().slice(0, 24) || e.tagName, r: e.getBoundingClientRect().toJSON(), shown: e.checkVisibility({ visibilityProperty: true }) }))
      .filter(({ r, shown }) => shown && r.width > 0 && r.height > 0 && r.bottom > 0 && r.top < innerHeight));
    assert.ok(targets.length >= 10, `${targets.length} targets on the first screen`);
    // Within a twentieth of a pixel: the chart's hotspots are placed in percent of
    // the chart, which rounds.
    const small = targets.filter(({ r }) => r.width < 24 - 0.05 || r.height < 24 - 0.05).map(({ name, r }) => `${name} ${r.width.toFixed(1)}×${r.height.toFixed(1)}`);
    assert.deepEqual(small, []);
    const overlaps = [];
    for (let i = 0; i < targets.length; i++) {
      for (let j = i + 1; j < targets.length; j++) {
        const [a, b] = [targets[i].r, targets[j].r];
        const w = Math.min(a.right, b.right) - Math.max(a.left, b.left);
        const h = Math.min(a.bottom, b.bottom) - Math.max(a.top, b.top);
        if (w > 0.05 && h > 0.05) overlaps.push(`${targets[i].name} / ${targets[j].name}`);
      }
    }
    assert.deepEqual(overlaps, []);
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('on a 390 × 844 phone a lesson\'s panel fits the width, its targets at least 24 × 24 px and none overlapping', async () => {
    const page = await open(PHONE, '?lesson=barrier-or-gain');
    // Step 2: a choice question's four options.
    await page.locator('#lesson-next').click();
    const fits = await page.locator('#lesson').evaluate((s) => s.scrollWidth <= s.clientWidth && document.documentElement.scrollWidth <= innerWidth);
    assert.ok(fits, 'nothing of the lesson panel sticks out at 390 px');
    const targets = await page.locator('#lesson').evaluate((s) => [...s.querySelectorAll('button, input')]
      .filter((e) => e.checkVisibility({ visibilityProperty: true }))
      .map((e) => ({ name: e.id || e.value || e.textContent.trim().slice(0, 24), r: e.getBoundingClientRect().toJSON() })));
    assert.equal(targets.length, 7, 'four options, check the answer, previous, next');
    assert.deepEqual(targets.filter(({ r }) => r.width < 24 || r.height < 24).map(({ name }) => name), []);
    const overlaps = targets.flatMap((a, i) => targets.slice(i + 1).filter((b) => Math.min(a.r.right, b.r.right) > Math.max(a.r.left, b.r.left) && Math.min(a.r.bottom, b.r.bottom) > Math.max(a.r.top, b.r.top)).map((b) => `${a.name} / ${b.name}`));
    assert.deepEqual(overlaps, []);
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('on a 390 × 844 phone every entry of the preset menu fits, its full title as a tooltip', async () => {
    const page = await open(PHONE);
    const cut = () => page.locator('#preset').evaluate((select) => {
      const style = getComputedStyle(select);
      const ctx = document.createElement('canvas').getContext('2d');
      ctx.font = `${style.fontSize} ${style.fontFamily}`;
      // The room for the text: the menu less its padding, border and arrow.
      const room = select.clientWidth - parseFloat(style.paddingLeft) - parseFloat(style.paddingRight) - 20;
      return [...select.options].filter((o) => !o.title || ctx.measureText(o.textContent).width > room).map((o) => `${o.textContent} (${Math.round(ctx.measureText(o.textContent).width)} px in ${Math.round(room)})`);
    });
    assert.deepEqual(await cut(), []);
    // And the other plant's.
    await page.locator('#plant').selectOption('vessel');
    assert.deepEqual(await page.locator('#preset option').evaluateAll((os) => os.map((o) => o.value)), ['vessel-figure-eight', 'vessel-at-rest']);
    assert.deepEqual(await cut(), []);
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('the vessel: inputs show their whole values, hints round them, the hull shows and the path keeps its 4 m × 2 m shape', async () => {
    const page = await open(DESKTOP, '?plant=vessel');
    await page.locator('#field-groups details').evaluateAll((ds) => { for (const d of ds) d.open = true; });
    const cut = await page.locator('#field-groups input[type=text]').evaluateAll((xs) => xs
      .filter((x) => x.offsetParent !== null && x.scrollWidth > x.clientWidth)
      .map((x) => `${x.id} "${x.value}" ${x.scrollWidth} px in ${x.clientWidth}`));
    assert.deepEqual(cut, []);
    // No number in a hint with more than four significant digits.
    const digits = (n) => n.replace('.', '').replace(/^0+/, '').length;
    const raw = (await page.locator('#field-groups .hint').allInnerTexts()).filter((h) => (h.match(/\d+\.\d+/g) ?? []).some((n) => digits(n) > 4));
    assert.deepEqual(raw, []);
    assert.match(await page.locator('.field[data-path="task.kappa_d"] .hint').innerText(), /^default: 1,2,2\.356 /);
    // The note says what the reference does: 4 m from west to east, 2 m from south
    // to north; the view draws it so, one scale for both (north up), the hull large
    // enough to see, and says that the hull is not to scale.
    await page.locator('#preset-note button.more').click();
    assert.match(await page.locator('#preset-note').innerText(), /4 m from west to east and 2 m from south to north/);
    // The hulls lie on one another at the start: the last scheme's is drawn on top.
    const color = await page.locator('#scheme-toggles input:checked').last().evaluate((x) => getComputedStyle(x.closest('label')).getPropertyValue('--scheme').trim());
    const drawn = await page.locator('#arm-canvas').evaluate((canvas, hex) => {
      const { width, height } = canvas;
      const data = canvas.getContext('2d').getImageData(0, 0, width, height).data;
      const rgb = [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16));
      const box = () => ({ x0: Infinity, x1: -Infinity, y0: Infinity, y1: -Infinity });
      const [all, hull] = [box(), box()];
      const grow = (b, x, y) => Object.assign(b, { x0: Math.min(b.x0, x), x1: Math.max(b.x1, x), y0: Math.min(b.y0, y), y1: Math.max(b.y1, y) });
      for (let y = 0; y < height; y++) {
        for (let x = 0; x < width; x++) {
          const p = (y * width + x) * 4;
          if (data[p + 3] === 0) continue;
          grow(all, x, y);
          if (rgb.every((v, i) => Math.abs(data[p + i] - v) < 30) && data[p + 3] > 200) grow(hull, x, y);
        }
      }
      const scale = width / canvas.clientWidth;
      return { path: [(all.x1 - all.x0) / scale, (all.y1 - all.y0) / scale], hull: Math.max(hull.x1 - hull.x0, hull.y1 - hull.y0) / scale };
    }, color);
    assert.ok(drawn.hull >= 30, `the hull is ${drawn.hull} px long`);
    const aspect = drawn.path[0] / drawn.path[1];
    assert.ok(Math.abs(aspect - 2) < 0.15, `the path is drawn ${drawn.path.map(Math.round).join(' × ')} px`);
    assert.ok(drawn.path[0] > 400, `the path is ${drawn.path[0]} px wide`);
    assert.match(await page.locator('#arm-legend').innerText(), /hulls not to scale/);
    assert.deepEqual(page.errors, []);
    await page.close();
  });
});
