// The saved state: get-state's `saved` restored by set-state in a fresh frame is
// the same state, run to the same metrics bytes; a malformed state is refused by
// name and changes nothing; a locked field keeps its value through set-state; and
// the page's Save state and Load state… buttons round-trip the file, a bad file's
// problems shown in words.
import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { start, openParent, openPage, finished, artifacts } from './harness.mjs';

const PIN = encodeURIComponent('preset=kappa-c&schemes=direct&direct.k=4&sim.t_f=1');
const ENSEMBLE = encodeURIComponent('seeds=2;first=1;draw=1;plant=10%');
const MAP = encodeURIComponent('vary=direct.k=4:16:2;scheme=direct;metric=iae;seeds=1');
/** A state far from the default: changed fields, two schemes, a pin, the side-by-side
 *  view, a time window, a chart's scale and an ensemble's and a map's definitions. */
const RICH = `preset=kappa-c&schemes=direct,smc&sim.t_f=1&direct.k=12&task.kappa_c=1.3,1.3&view=side&window=0.1,0.9&scales=torque1:bounds&pin=${PIN}&ensemble=${ENSEMBLE}&map=${MAP}`;

/** The metrics of the last `run-finished` event of `api` since event `n`. */
async function lastMetrics(api, n) {
  const events = await api.since('els-playground:run-finished', n);
  return events.at(-1).metrics;
}

describe('saved state', () => {
  let env;
  before(async () => { env = await start(); });
  after(async () => { await env.close(); });

  test('get-state\'s saved state, set-state in a fresh frame: the same state, the same metrics bytes, the pin, ensemble and map run again', async () => {
    // controls=direct.k: the map varies a field the student may change.
    const source = await openParent(env, `embed=1&controls=direct.k&${RICH}`);
    await source.frame.waitForFunction(() => document.querySelector('#pins li')?.dataset.ready === 'true', null, { timeout: 120_000 });
    const { saved, metrics } = await source.state();
    assert.equal(saved.format, 'els-playground-state');
    assert.equal(saved.version, 2);
    assert.deepEqual(Object.keys(saved), ['format', 'version', 'plant', 'preset', 'fields', 'schemes', 'view', 'window', 'scales', 'pins', 'ensemble', 'map', 'lesson']);
    assert.deepEqual(saved.fields, { 'direct.k': '12', 'task.kappa_c': '1.3,1.3', 'sim.t_f': '1' });
    assert.deepEqual(saved.schemes, ['direct', 'smc']);
    assert.equal(saved.view, 'side');
    assert.equal(saved.window, '0.1,0.9');
    assert.deepEqual(saved.scales, { torque1: 'bounds' });
    // In a frame a link's pin differs only in what the student may change (direct.k).
    assert.deepEqual(saved.pins, [{ preset: 'kappa-c', schemes: ['direct'], fields: { 'direct.k': '4', 'task.kappa_c': '1.3,1.3', 'sim.t_f': '1' } }]);
    assert.equal(saved.ensemble, decodeURIComponent(ENSEMBLE));
    assert.equal(saved.map, decodeURIComponent(MAP));

    const target = await openParent(env, 'embed=1&controls=direct.k&sim.t_f=1');
    const before = await target.state();
    assert.notDeepEqual(before.saved, saved);
    const n = await target.count();
    await target.send({ type: 'els-playground:set-state', state: saved, id: 'restore' });
    const restored = await target.waitFor('els-playground:state-restored', n);
    assert.equal(restored.id, 'restore');
    assert.deepEqual(restored.saved, saved);
    await target.waitFor('els-playground:run-finished', n);
    // The pin is simulated again, and the ensemble and the map run again.
    await target.frame.waitForFunction(() => document.querySelector('#pins li')?.dataset.ready === 'true', null, { timeout: 120_000 });
    await target.frame.waitForFunction(() => ['ens-section', 'map-section'].every((id) => document.getElementById(id).dataset.state === 'done'), null, { timeout: 120_000 });
    const after = await target.state();
    assert.deepEqual(after.saved, saved);
    assert.equal(JSON.stringify(after.saved), JSON.stringify(saved));
    assert.equal(JSON.stringify(await lastMetrics(target, n)), JSON.stringify(metrics));
    assert.equal(JSON.stringify(after.metrics), JSON.stringify(metrics));
    assert.equal((await target.since('els-playground:run-started', n)).length, 1, 'one run for the set-state');
    assert.deepEqual(await target.since('els-playground:error', n), []);
    // What the frame shows and its URL follow the state.
    const frame = target.frame;
    assert.equal(await frame.locator('#pins li span').innerText(), await source.frame.locator('#pins li span').innerText());
    assert.equal(await frame.locator('input[name=view][value=side]').isChecked(), true);
    // The same parameters (a pin's own in any order).
    const sorted = (text) => [...new URLSearchParams(text)].map(([k, v]) => `${k}=${k === 'pin' ? sorted(v) : v}`).sort().join('&');
    const params = async (f) => sorted((await f.evaluate(() => location.hash)).slice(1));
    assert.deepEqual(await params(frame), await params(source.frame));
    // The ensemble's definition came back into its form.
    assert.equal(await frame.locator('#ens-seeds').inputValue(), '2');
    assert.equal(await frame.locator('#ens-plant').inputValue(), '10');
    assert.deepEqual(source.parent.errors, []);
    assert.deepEqual(target.parent.errors, []);
    await source.parent.close();
    await target.parent.close();
  });

  test('a malformed state is refused whole, each problem by name, and changes nothing', async () => {
    const api = await openParent(env, 'embed=1&preset=kappa-c&schemes=direct&sim.t_f=1&direct.k=9');
    const { saved } = await api.state();
    const n = await api.count();
    const cases = [
      [{ ...saved, version: 3 }, /^the set-state request was refused, and nothing changed: version 3 is not known: this page reads versions 1 and 2$/],
      [{ ...saved, score: 1 }, /: unknown key "score"$/],
      [{ ...saved, fields: { ...saved.fields, 'plant.bogus': 1 } }, /: unknown field "plant\.bogus"$/],
      [{ ...saved, fields: { ...saved.fields, 'direct.k': -1 } }, /: direct\.k: k, .* = -1: must be /],
      [{ ...saved, schemes: ['direct', 'bogus'] }, /: schemes: unknown scheme "bogus" \(the schemes: /],
      [{ ...saved, preset: 'vessel-at-rest', schemes: ['direct', 'bogus'] }, /preset "vessel-at-rest" is of the vessel plant, not of two_link_arm .*; schemes: unknown scheme "bogus"/],
    ];
    for (const [i, [state]] of cases.entries()) await api.send({ type: 'els-playground:set-state', state, id: i });
    await api.parent.waitForFunction(([k, count]) => window.events.slice(k).filter((e) => e.type === 'els-playground:error').length >= count, [n, cases.length]);
    const errors = await api.since('els-playground:error', n);
    for (const [i, [, says]] of cases.entries()) {
      const event = errors.find((e) => e.id === i);
      assert.match(event?.message ?? '', says, `case ${i}: ${JSON.stringify(event)}`);
      assert.ok(Array.isArray(event.errors) && event.errors.length >= 1);
    }
    await api.parent.waitForTimeout(300);
    const after = await api.state();
    assert.equal(JSON.stringify(after.saved), JSON.stringify(saved));
    assert.equal((await api.since('els-playground:run-started', n)).length, 0);
    assert.equal((await api.since('els-playground:state-restored', n)).length, 0);
    assert.deepEqual(api.parent.errors, []);
    await api.parent.close();
  });

  test('a locked field keeps its value through set-state, reported by name; the rest is applied; the lesson\'s plant stays', async () => {
    const api = await openParent(env, 'embed=1&preset=kappa-c&schemes=direct&controls=direct.k&locked=task.kappa_c&task.kappa_c=1.5,1.5&sim.t_f=1');
    const { saved } = await api.state();
    let n = await api.count();
    const pin = { preset: 'kappa-c', schemes: ['direct'], fields: { 'task.kappa_c': '0.5,0.5', 'direct.k': '3' } };
    const wanted = { ...saved, schemes: ['direct', 'smc'], fields: { 'task.kappa_c': '0.5,0.5', 'direct.k': '7', 'sim.t_f': '2' }, pins: [pin] };
    await api.send({ type: 'els-playground:set-state', state: wanted, id: 'locked' });
    const restored = await api.waitFor('els-playground:state-restored', n);
    const refused = (await api.since('els-playground:error', n)).filter((e) => e.field === 'task.kappa_c');
    assert.equal(refused.length, 1);
    assert.match(refused[0].message, /^κ_c, .* is locked \(locked=\): it keeps 1\.5,1\.5$/);
    assert.deepEqual(restored.saved.fields, { 'task.kappa_c': '1.5,1.5', 'direct.k': '7', 'sim.t_f': '2' });
    // The pin takes the locked value too (and the course page's others).
    assert.deepEqual(restored.saved.pins, [{ ...pin, fields: { 'task.kappa_c': '1.5,1.5', 'direct.k': '3' } }]);
    await api.waitFor('els-playground:run-finished', n);
    const state = await api.state();
    assert.deepEqual(state.scenario.task.kappa_c, [1.5, 1.5]);
    assert.equal(state.scenario.direct.k, 7);
    assert.equal(state.scenario.sim.t_f, 2);
    assert.deepEqual(state.schemes, ['direct', 'smc']);
    assert.equal(await api.frame.locator('.field[data-path="task.kappa_c"] input').first().isDisabled(), true);
    // A state of another plant is refused whole.
    n = await api.count();
    await api.send({ type: 'els-playground:set-state', state: { ...saved, plant: 'vessel', preset: 'vessel-at-rest', fields: {} }, id: 'plant' });
    const other = await api.waitFor('els-playground:error', n);
    assert.equal(other.id, 'plant');
    assert.match(other.message, /: plant vessel: this frame's lesson keeps its plant, two_link_arm$/);
    assert.equal(JSON.stringify((await api.state()).saved), JSON.stringify(state.saved));
    assert.deepEqual(api.parent.errors, []);
    await api.parent.close();
  });

  test('Save state downloads the state, Load state… restores it exactly; a bad file is refused in words and changes nothing', async () => {
    const saveState = async (page) => {
      const [download] = await Promise.all([page.waitForEvent('download'), page.locator('#save-state').click()]);
      return { name: download.suggestedFilename(), text: readFileSync(await download.path(), 'utf8') };
    };
    const loadState = async (page, path) => {
      const [chooser] = await Promise.all([page.waitForEvent('filechooser'), page.locator('#state-file').click()]);
      await chooser.setFiles(path);
    };
    const pinned = (page) => page.waitForFunction(() => document.querySelector('#pins li')?.dataset.ready === 'true', null, { timeout: 120_000 });
    const source = await openPage(env.context, `${env.base}#${RICH.replace(/&ensemble=[^&]*&map=[^&]*/, '')}`);
    await pinned(source);
    const saved = await saveState(source);
    assert.equal(saved.name, 'els-state-kappa-c.json');
    assert.ok(saved.text.endsWith('}\n'));
    const value = JSON.parse(saved.text);
    assert.equal(saved.text, `${JSON.stringify(value, null, 2)}\n`);
    assert.deepEqual(value.fields, { 'direct.k': '12', 'task.kappa_c': '1.3,1.3', 'sim.t_f': '1' });
    const file = join(artifacts, 'els-state-kappa-c.json');
    writeFileSync(file, saved.text);

    const page = await openPage(env.context, `${env.base}?preset=gentle-start&sim.t_f=1`);
    const runs = (await finished(page, 0)).runs;
    // The file input, drawn as a button, comes after Save state by Tab.
    await page.focus('#save-state');
    await page.keyboard.press('Tab');
    assert.equal(await page.evaluate(() => document.activeElement.id), 'state-file');
    assert.equal(await page.locator('#state-file').evaluate((x) => x.labels[0].textContent), 'Load state…');
    await loadState(page, file);
    await finished(page, runs);
    await pinned(page);
    assert.match(await page.locator('#run-state').innerText(), /^Up to date\. Loaded els-state-kappa-c\.json; Back returns to the scenario before\.$/);
    assert.equal((await saveState(page)).text, saved.text);
    assert.equal(await page.locator('#preset').inputValue(), 'kappa-c');
    assert.equal(await page.locator('input[name=view][value=side]').isChecked(), true);
    assert.deepEqual([await page.locator('#t-from').inputValue(), await page.locator('#t-to').inputValue()], ['0.1', '0.9']);
    assert.deepEqual(await page.locator('#scheme-toggles input:checked').evaluateAll((xs) => xs.map((x) => x.value)), ['direct', 'smc']);
    assert.equal(await page.locator('.field[data-path="direct.k"] input').inputValue(), '12');
    assert.equal(await page.locator('#metrics').innerText(), await source.locator('#metrics').innerText());

    // A file of a later version and with an unknown field, then one that is not JSON.
    const hash = await page.evaluate(() => location.hash);
    const done = (await page.evaluate(() => window.__els.runs));
    const bad = join(artifacts, 'els-state-bad.json');
    writeFileSync(bad, JSON.stringify({ ...value, version: 3 }));
    await loadState(page, bad);
    const warning = page.locator('#link-warning');
    await warning.waitFor({ state: 'visible' });
    assert.equal(await warning.locator('#link-warning-text').innerText(), 'els-state-bad.json was not loaded, and nothing changed: version 3 is not known: this page reads versions 1 and 2.');
    writeFileSync(bad, JSON.stringify({ ...value, fields: { 'direct.k': 'abc', 'plant.bogus': '1' } }));
    await loadState(page, bad);
    await page.waitForFunction(() => document.getElementById('link-warning-text').textContent.includes('bogus'));
    assert.match(await warning.innerText(), /unknown field "plant\.bogus"/);
    writeFileSync(bad, JSON.stringify({ ...value, fields: { 'direct.k': 'abc' } }));
    await loadState(page, bad);
    await page.waitForFunction(() => document.getElementById('link-warning-text').textContent.includes('abc'));
    assert.match(await warning.innerText(), /direct\.k: k, .*: "abc" is not a number/);
    writeFileSync(bad, '{ "format": ');
    await loadState(page, bad);
    await page.waitForFunction(() => document.getElementById('link-warning-text').textContent.includes('not JSON'));
    await page.waitForTimeout(300);
    assert.equal(await page.evaluate(() => location.hash), hash);
    assert.equal(await page.evaluate(() => window.__els.runs), done);
    assert.equal((await saveState(page)).text, saved.text);
    assert.deepEqual(page.errors, []);
    assert.deepEqual(source.errors, []);
    await page.close();
    await source.close();
  });
});
