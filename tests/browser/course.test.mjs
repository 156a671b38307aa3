// The page as a student meets it, in headless Debian chromium: statuses and messages
// in words, ↺ to the preset's value, out-of-date charts while an input is invalid,
// errors announced once typing pauses, and an empty scheme selection said in words.
import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { start, openPage, finished, runs, setField } from './harness.mjs';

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
});
