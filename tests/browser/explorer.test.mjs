// The robustness explorer in headless Debian chromium: an ensemble's bands and
// table against `els ensemble` for the same definition, Stop keeping what
// finished, a scenario change dropping the bands; a map filling in, a cell click
// loading its scenario, and Stop.
import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { start, openPage, finished, runs, setField, artifacts, repo } from './harness.mjs';

const els = join(repo, 'target/release/els');

/** The text of the file the button `name` downloads. */
async function downloaded(page, name) {
  const download = page.waitForEvent('download');
  await page.locator('button', { hasText: name }).first().click();
  return readFileSync(await (await download).path(), 'utf8');
}

/** The SVG text of the chart of `signal`, as its SVG button downloads it. */
async function chartSvg(page, signal) {
  const download = page.waitForEvent('download');
  await page.locator(`figure.plot[data-signal=${signal}] button`, { hasText: 'SVG' }).click();
  return readFileSync(await (await download).path(), 'utf8');
}

const settled = (page, section) => page.waitForFunction(
  (id) => ['done', 'stopped'].includes(document.getElementById(id).dataset.state), section, { timeout: 120_000 });

/** Sets the map form: `x` and `y` as [field, from, to, points, log]. */
async function defineMap(page, x, y, extra = {}) {
  for (const [axis, [field, from, to, n, log]] of [['x', x], ['y', y]]) {
    await page.selectOption(`#map-${axis}-field`, field);
    await page.fill(`#map-${axis}-from`, from);
    await page.fill(`#map-${axis}-to`, to);
    await page.fill(`#map-${axis}-n`, n);
    await page.setChecked(`#map-${axis}-log`, log);
  }
  if (extra.metric) await page.selectOption('#map-metric', extra.metric);
}

/** The type-7 quantile p of sorted values, as the module computes it. */
function quantile(sorted, p) {
  const h = (sorted.length - 1) * p;
  const lo = Math.floor(h);
  const hi = Math.min(lo + 1, sorted.length - 1);
  return sorted[lo] + (h - lo) * (sorted[hi] - sorted[lo]);
}

describe('robustness panel', () => {
  let context, base, close;
  before(async () => ({ context, base, close } = await start()));
  after(() => close());

  test('an ensemble draws its bands, and its runs.csv, bands and table are those of els ensemble', async () => {
    const page = await openPage(context, `${base}#preset=kappa-c&schemes=direct,smc&sim.t_f=2`);
    await page.fill('#ens-seeds', '6');
    await page.fill('#ens-plant', '20');
    await page.selectOption('#ens-actuator-law', 'normal');
    await page.fill('#ens-actuator', '5');
    await page.click('#ens-run');
    await settled(page, 'ens-section');
    assert.match(await page.locator('#ens-state').innerText(), /^Done: 12 runs/);
    assert.match(await page.evaluate(() => location.hash), /ensemble=seeds%3D6%3Bfirst%3D1%3Bdraw%3D1%3Bplant%3D20%25%3Bactuator%3Dnormal%3A5%25/);

    const pageRuns = await downloaded(page, 'runs.csv');
    const pageBands = await downloaded(page, 'bands-direct.csv');
    const out = mkdtempSync(join(tmpdir(), 'els-ensemble-'));
    const config = JSON.parse(readFileSync(join(repo, 'scenarios/kappa-c.json'), 'utf8'));
    config.sim = { ...config.sim, t_f: 2 };
    writeFileSync(join(out, 'scenario.json'), JSON.stringify(config));
    execFileSync(els, ['ensemble', '--config', join(out, 'scenario.json'), '--seeds', '6', '--perturb', 'plant=20%',
      '--perturb', 'actuator=normal:5%', '--scheme', 'direct', '--scheme', 'smc', '--out', out], { stdio: 'pipe' });
    assert.equal(pageRuns, readFileSync(join(out, 'runs.csv'), 'utf8'), 'runs.csv as els ensemble writes it');
    assert.equal(pageBands, readFileSync(join(out, 'bands-direct.csv'), 'utf8'), 'bands as els ensemble writes them');

    // The table's IAE of joint 1: median [5 %, 95 %] of the runs' iae1, per scheme.
    const [head, ...lines] = pageRuns.trim().split('\n');
    const col = head.split(',').indexOf('iae1');
    const cell = (v) => String(Number(v.toPrecision(4)));
    const table = await page.locator('.ensemble-table').evaluate((t) =>
      Object.fromEntries([...t.querySelectorAll('tbody tr')].map((tr) => [tr.dataset.row, [...tr.querySelectorAll('td')].map((td) => td.textContent)])));
    ['direct', 'smc'].forEach((scheme, k) => {
      const v = lines.filter((l) => l.startsWith(`${scheme},`)).map((l) => Number(l.split(',')[col])).sort((a, b) => a - b);
      assert.equal(table.iae1[k], `${cell(quantile(v, 0.5))} [${cell(quantile(v, 0.05))}, ${cell(quantile(v, 0.95))}]`);
    });
    assert.deepEqual(table.ran, ['6 of 6 (100 %)', '6 of 6 (100 %)']);

    // The bands are on the error chart: two shaded polygons and the legend per scheme.
    const svg = await chartSvg(page, 'error1');
    assert.equal((svg.match(/<polygon opacity="0\.16"/g) ?? []).length, 2, 'one outer band per scheme');
    assert.match(svg, /Direct \(30\): median, 50 and 90 % of 6 runs/);
    assert.match(await page.locator('figure.plot[data-signal=error1] img').getAttribute('alt'), /Direct \(30\), median of 6 runs: from/);
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('Stop keeps the runs that finished, and a scenario change drops the bands', async () => {
    const page = await openPage(context, `${base}#preset=kappa-c&schemes=direct`);
    await page.fill('#ens-seeds', '400');
    await page.click('#ens-run');
    await page.waitForFunction(() => document.getElementById('ens-progress').value >= 4 / 400);
    await page.click('#ens-stop');
    await settled(page, 'ens-section');
    const state = await page.locator('#ens-state').innerText();
    const [, kept] = state.match(/^Stopped: (\d+) of 400 runs finished and kept/);
    const csv = await downloaded(page, 'runs.csv');
    assert.equal(csv.trim().split('\n').length - 1, Number(kept), 'runs.csv has every kept run');
    assert.deepEqual(await page.locator('.ensemble-table tr[data-row=ran] td').allTextContents(), [`${kept} of ${kept} (100 %)`]);
    assert.match(await chartSvg(page, 'tracking1'), new RegExp(`median, 50 and 90 % of ${kept} runs`));

    const before = await runs(page);
    await setField(page, 'direct.k', '20');
    await finished(page, before);
    assert.match(await page.locator('#ens-state').innerText(), /scenario changed/);
    assert.equal(await page.locator('.ensemble-table').count(), 0);
    assert.doesNotMatch(await chartSvg(page, 'tracking1'), /median, 50 and 90 %/);
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('a bad definition is refused with the field named, and nothing runs', async () => {
    const page = await openPage(context, `${base}#preset=kappa-c&schemes=direct`);
    await page.fill('#ens-seeds', '0');
    await page.click('#ens-run');
    assert.equal(await page.locator('#ens-error').innerText(), 'Runs per scheme = 0: must be a whole number from 1 to 1000');
    await page.fill('#ens-seeds', '5');
    await page.fill('#ens-plant', '150');
    await page.click('#ens-run');
    assert.match(await page.locator('#ens-error').innerText(), /^Plant parameters = 150: must be from 0 to 100 %/);
    assert.equal(await page.locator('#ens-section').getAttribute('data-state'), 'idle');
    await page.close();
  });

  test('the forms take their limits and menus from the module: a changed limit reaches the message', async () => {
    // The module's glue, served with `forms()` changed as a change of the Rust
    // limits would change it: the page must say the new limits.
    const page = await openPage(context);
    await page.route('**/pkg/els_playground.js', async (route) => {
      const glue = await (await route.fetch()).text();
      assert.match(glue, /export function forms\(\)/);
      const changed = glue.replace('export function forms()', 'function moduleForms()') + `
export function forms() {
  const f = moduleForms();
  f.ensemble.fields[0].max = 7;
  f.map.points.max = 9;
  f.map.outcomes = f.map.outcomes.slice(0, 2);
  return f;
}`;
      await route.fulfill({ body: changed, contentType: 'text/javascript' });
    });
    await page.goto(`${base}#preset=kappa-c&schemes=direct`);
    await finished(page, 0);
    await page.fill('#ens-seeds', '8');
    await page.click('#ens-run');
    assert.equal(await page.locator('#ens-error').innerText(), 'Runs per scheme = 8: must be a whole number from 1 to 7');
    await page.fill('#map-x-n', '10');
    await page.click('#map-run');
    assert.match(await page.locator('#map-error').innerText(), /points = 10: must be a whole number from 2 to 9$/);
    assert.equal(await page.locator('#map-metric option').count(), 2);
    assert.deepEqual(page.errors, []);
    await page.close();
  });
});

describe('map view', () => {
  let context, base, close;
  before(async () => ({ context, base, close } = await start()));
  after(() => close());

  test('a map fills in, its grid.csv is els sweep\'s, and a cell click loads its scenario', async () => {
    const page = await openPage(context, `${base}#preset=gentle-start&schemes=direct&sim.t_f=1`);
    // q0 of joint 1 up to 0.3 passes the error bound 0.22: those cells are not allowed.
    await defineMap(page, ['task.q0[0]', '0.05', '0.3', '6', false], ['direct.k', '4', '64', '5', true], { metric: 'iae' });
    await page.click('#map-run');
    await settled(page, 'map-section');
    assert.match(await page.locator('#map-state').innerText(), /^Done: 30 cells in .* s; 10 cell\(s\) are not allowed/);
    const grid = await downloaded(page, 'grid.csv');
    const out = mkdtempSync(join(tmpdir(), 'els-sweep-'));
    const config = JSON.parse(readFileSync(join(repo, 'scenarios/gentle-start.json'), 'utf8'));
    config.sim = { ...config.sim, t_f: 1 };
    writeFileSync(join(out, 'scenario.json'), JSON.stringify(config));
    execFileSync(els, ['sweep', '--config', join(out, 'scenario.json'), '--vary', 'task.q0[0]=0.05:0.3:6', '--vary', 'direct.k=4:64:5:log',
      '--scheme', 'direct', '--metric', 'iae', '--out', out], { stdio: 'pipe' });
    assert.equal(grid, readFileSync(join(out, 'grid.csv'), 'utf8'), 'grid.csv as els sweep writes it');
    assert.match(await page.locator('#map-image').getAttribute('alt'), /^Direct \(30\): iae, sum over the DOFs over task\.q0\[0\] × direct\.k\. 30 of 30 cells finished: .*10 are not allowed\. Lowest /);

    // The cell at the first axis's second point and the second axis's last: hover, then click.
    const box = await page.locator('#map-image').boundingBox();
    const edges = await page.evaluate(() => document.getElementById('map-image').dataset.edges);
    const { x: xs, y: ys } = JSON.parse(edges);
    const scale = box.width / (await page.locator('#map-image').evaluate((img) => img.width));
    const at = (i, j) => ({ x: box.x + scale * (xs[i] + xs[i + 1]) / 2, y: box.y + scale * (ys[j] + ys[j + 1]) / 2 });
    let p = at(1, 4);
    await page.mouse.move(p.x, p.y);
    const [head, ...lines] = grid.trim().split('\n');
    const cell = lines[1 * 5 + 4].split(',');
    const num = (v) => String(Number(Number(v).toPrecision(4)));
    assert.equal(await page.locator('#map-readout').innerText(),
      `task.q0[0] = ${num(cell[0])}, direct.k = ${num(cell[1])}: ran to the end; iae, sum over the DOFs ${num(cell[head.split(',').indexOf('iae')])}. Click (or Enter) to load it.`);
    p = at(5, 0);
    await page.mouse.move(p.x, p.y);
    assert.match(await page.locator('#map-readout').innerText(), /^task\.q0\[0\] = 0\.3, direct\.k = 4: not allowed, so not run: /);

    const before = await runs(page);
    p = at(1, 4);
    await page.mouse.click(p.x, p.y);
    await finished(page, before);
    assert.equal(await page.locator('.field[data-path="direct.k"] input').inputValue(), '64');
    assert.equal(await page.locator('.field[data-path="task.q0"] input').first().inputValue(), String(Number(cell[0])));
    assert.match(await page.evaluate(() => location.hash), /direct\.k=64/);
    // By keyboard: from the cell clicked, one to the left, then Enter.
    await page.focus('#map-image');
    await page.keyboard.press('ArrowLeft');
    assert.match(await page.locator('#map-readout').innerText(), /^task\.q0\[0\] = 0\.05, direct\.k = 64: ran to the end/);
    const loaded = await runs(page);
    await page.keyboard.press('Enter');
    await finished(page, loaded);
    assert.equal(await page.locator('.field[data-path="task.q0"] input').first().inputValue(), '0.05');
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('Stop keeps the cells that finished, and the link holds the definition', async () => {
    const page = await openPage(context, `${base}#preset=gentle-start&schemes=direct`);
    await defineMap(page, ['task.q0[0]', '0.01', '0.2', '32', true], ['direct.k', '4', '64', '32', true]);
    await page.click('#map-run');
    await page.waitForFunction(() => document.getElementById('map-progress').value >= 20 / 1024);
    await page.click('#map-stop');
    await settled(page, 'map-section');
    const [, kept] = (await page.locator('#map-state').innerText()).match(/^Stopped: (\d+) of 1024 cells finished and kept/);
    assert.equal((await downloaded(page, 'grid.csv')).trim().split('\n').length - 1, Number(kept));
    const hash = await page.evaluate(() => location.hash);
    assert.match(hash, /map=vary%3Dtask\.q0%5B0%5D%3D0\.01%3A0\.2%3A32%3Alog%3Bvary%3Ddirect\.k%3D4%3A64%3A32%3Alog%3Bscheme%3Ddirect%3Bmetric%3Dstatus%3Bseeds%3D1/);
    // The link opens with the same definition and runs it.
    const again = await openPage(context, `${base}${hash}`);
    assert.equal(await again.locator('#map-x-n').inputValue(), '32');
    await again.waitForFunction(() => document.getElementById('map-section').dataset.state === 'running');
    await again.click('#map-stop');
    assert.deepEqual([...page.errors, ...again.errors], []);
    await page.close();
    await again.close();
  });

  test('a map over one field, the initial error\'s share of its bound, loads q0 from a cell', async () => {
    const page = await openPage(context, `${base}#preset=gentle-start&schemes=direct&sim.t_f=1`);
    await page.selectOption('#map-x-field', 'e0/kappa');
    assert.equal(await page.locator('#map-x-from').inputValue(), '0.05');
    await page.fill('#map-x-from', '0.1');
    await page.fill('#map-x-to', '0.9');
    await page.fill('#map-x-n', '3');
    await page.selectOption('#map-y-field', '');
    await page.click('#map-run');
    await settled(page, 'map-section');
    assert.match(await page.locator('#map-state').innerText(), /^Done: 3 cells/);
    const { x: xs } = JSON.parse(await page.locator('#map-image').getAttribute('data-edges'));
    assert.equal(xs.length, 4, 'one edge more than cells');
    const box = await page.locator('#map-image').boundingBox();
    const scale = box.width / (await page.locator('#map-image').evaluate((img) => img.width));
    const before = await runs(page);
    await page.mouse.click(box.x + scale * (xs[2] + xs[3]) / 2, box.y + box.height / 2);
    await finished(page, before);
    // gentle-start's initial error is (0.05, 0.025) rad against κ = 0.22: at 0.9 of it, q0 = 0.198 on joint 1.
    const q0 = await page.locator('.field[data-path="task.q0"] input').first().inputValue();
    assert.ok(Math.abs(Number(q0) - 0.198) < 1e-9, q0);
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('a bad map definition names the field', async () => {
    const page = await openPage(context, `${base}#preset=kappa-c&schemes=direct`);
    await defineMap(page, ['direct.k', '4', '64', '300', true], ['task.delta[0]', '0.1', '1', '4', false]);
    await page.click('#map-run');
    assert.equal(await page.locator('#map-error').innerText(), 'First field (k, direct gain): points = 300: must be a whole number from 2 to 256');
    await page.fill('#map-x-n', '4');
    await page.fill('#map-x-from', '-5');
    await page.setChecked('#map-x-log', false);
    await page.click('#map-run');
    assert.match(await page.locator('#map-error').innerText(), /^First field \(k, direct gain\): direct\.k = -5 is outside its range/);
    assert.equal(await page.locator('#map-section').getAttribute('data-state'), 'idle');
    await page.close();
  });

  test('the field menus follow the plant, and a chosen field\'s range starts around its current value', async () => {
    const page = await openPage(context, `${base}#preset=kappa-c&schemes=direct&sim.t_f=1`);
    let before = await runs(page);
    await setField(page, 'direct.k', '20');
    await finished(page, before);
    await page.selectOption('#map-x-field', 'direct.k');
    assert.deepEqual([await page.inputValue('#map-x-from'), await page.inputValue('#map-x-to')], ['5', '80']);
    before = await runs(page);
    await page.selectOption('#plant', 'vessel');
    const options = await page.locator('#map-x-field option').allInnerTexts();
    assert.ok(options.some((o) => /, x position$/.test(o)) && options.some((o) => /, heading$/.test(o)), `the vessel's DOFs: ${options.slice(0, 6)}`);
    assert.ok(!options.some((o) => /joint 1/.test(o)), 'no joint of the arm');
    await finished(page, before);
    assert.deepEqual(page.errors, []);
    await page.close();
  });
});

// The picture on the page is a blob URL that the page's CSP (connect-src 'self')
// keeps fetch from reading: these tests' context bypasses it to compare the
// picture shown with the SVG the page exports.
describe('map pictures as shown', () => {
  let context, base, close;
  before(async () => ({ context, base, close } = await start({ bypassCSP: true })));
  after(() => close());

  test('the map opens on the direct law over κ_c and the initial error\'s share of its bound, its axes named by the catalog', async () => {
    const page = await openPage(context, `${base}#preset=kappa-c&schemes=direct&sim.t_f=1`);
    // The map's panel is built after the first screen: wait for its form.
    await page.waitForFunction(() => !document.getElementById('map-section').inert && document.getElementById('map-x-field').value !== '');
    const form = async () => Object.fromEntries(await Promise.all(['x-field', 'x-from', 'x-to', 'x-n', 'y-field', 'y-from', 'y-to', 'y-n', 'scheme', 'metric']
      .map(async (id) => [id, await page.inputValue(`#map-${id}`)])));
    assert.deepEqual(await form(), {
      'x-field': 'task.kappa_c', 'x-from': '0.12', 'x-to': '1.62', 'x-n': '16',
      'y-field': 'e0/kappa', 'y-from': '0.05', 'y-to': '0.95', 'y-n': '16',
      scheme: 'direct', metric: 'status',
    });
    // Three points a side, to draw it quickly.
    await page.fill('#map-x-n', '3');
    await page.fill('#map-y-n', '3');
    await page.click('#map-run');
    await settled(page, 'map-section');
    const texts = (svg) => [...svg.matchAll(/<text[^>]*>\s*([^<]*?)\s*<\/text>/g)].map((m) => m[1]);
    const exported = texts(await downloaded(page, 'heatmap.svg'));
    const shown = texts(await page.locator('#map-image').evaluate(async (img) => (await fetch(img.src)).text()));
    for (const words of [exported, shown]) {
      assert.ok(words.includes('κ_c, output bound |q| &lt; κ_c, every DOF (rad)'), `the first axis by its catalog name and unit: ${words}`);
      assert.ok(words.includes('e0/kappa: initial error / its bound κ (largest over the DOFs)'), 'the second by the sweep axis\'s own label');
      assert.ok(!words.includes('task.kappa_c') && !words.includes('e0/kappa'), 'no raw path as an axis label');
    }
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('a map stopped early draws the cells not run faded and counts them in its legend', async () => {
    const page = await openPage(context, `${base}#preset=gentle-start&schemes=direct&sim.t_f=1`);
    await defineMap(page, ['task.q0[0]', '0.01', '0.2', '64', true], ['direct.k', '4', '64', '64', true]);
    await page.click('#map-run');
    await page.waitForFunction(() => document.getElementById('map-progress').value >= 20 / 4096);
    await page.click('#map-stop');
    await settled(page, 'map-section');
    const { notRun } = await page.evaluate(() => window.__elsMap);
    const [, kept] = (await page.locator('#map-state').innerText()).match(/^Stopped: (\d+) of 4096 cells finished and kept/);
    assert.equal(notRun, 4096 - Number(kept), 'the job counts the cells not run');
    assert.ok(notRun > 0 && notRun < 4096 - 19, `${kept} cells kept`);
    const { x: xs, y: ys } = JSON.parse(await page.locator('#map-image').getAttribute('data-edges'));
    const [left, right, top, bottom] = [Math.min(...xs), Math.max(...xs), Math.min(...ys), Math.max(...ys)];
    /** The count in the legend's "not run" entry, and the faded cells on the map. */
    const count = (svg) => {
      const legend = svg.match(/not run \((\d+) of 4096 cells\)/);
      const faded = [...svg.matchAll(/<rect x="(-?\d+)" y="(-?\d+)" width="\d+" height="\d+" opacity="0.3"/g)]
        .filter(([, x, y]) => x >= left && x < right && y >= top && y < bottom).length;
      return { legend: legend && Number(legend[1]), faded };
    };
    const exported = count(await downloaded(page, 'heatmap.svg'));
    const shown = count(await page.locator('#map-image').evaluate(async (img) => (await fetch(img.src)).text()));
    assert.deepEqual(exported, { legend: notRun, faded: notRun }, 'the exported SVG');
    assert.deepEqual(shown, { legend: notRun, faded: notRun }, 'the picture on the page');
    await page.locator('#map-section').screenshot({ path: join(artifacts, 'map-stopped.png') });
    assert.deepEqual(page.errors, []);
    await page.close();
  });
});
