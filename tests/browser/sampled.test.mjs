// SMC's one-step sampled view: under the torque chart, while SMC is drawn as its
// sliding solution, a button samples the controllers at 1 kHz through the page's
// normal path for a field (input, permalink, runs), the torque line then reports
// SMC's chattering, and the way back returns to continuous time. An embed offers
// it only when the student may change the sampling period.
import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { start, openPage, finished, runs } from './harness.mjs';

const offer = (page) => page.locator('figure.plot[data-signal=torque1] p.look button.offer');
const torqueLine = (page) => page.locator('figure.plot[data-signal=torque1] p.look').innerText();
const tsInput = (page) => page.locator('.field[data-path="digital.ts"] input[type=text]');
const linkParam = (page, key) => new URLSearchParams(new URL(page.url()).hash.slice(1)).get(key);

describe('sampled view of SMC', () => {
  let env;
  before(async () => { env = await start(); });
  after(async () => { await env.close(); });

  test('the torque chart samples the controllers at 1 kHz and comes back to continuous time', async () => {
    const page = await openPage(env.context, env.base);
    assert.match(await torqueLine(page), /SMC \[20\] is drawn as its sliding solution/);
    assert.doesNotMatch(await torqueLine(page), /SMC \[20\]'s τ1 chatters|chatters for .*SMC/);
    // One button, beside the first torque chart's line: a real button, a finger's target.
    assert.equal(await page.locator('button.offer').count(), 1);
    const button = offer(page);
    assert.equal(await button.innerText(), 'Sample the controllers at 1 kHz');
    const box = await button.boundingBox();
    assert.ok(box.width >= 24 && box.height >= 24, `target ${box.width} × ${box.height}`);
    assert.equal(await button.evaluate((b) => b.tagName), 'BUTTON');
    assert.equal(await tsInput(page).inputValue(), '0');

    let n = await runs(page);
    await button.focus();
    await page.keyboard.press('Enter');
    await finished(page, n);
    assert.equal(await tsInput(page).inputValue(), '0.001', "the field's input");
    assert.equal(linkParam(page, 'digital.ts'), '0.001', 'the permalink');
    const sampled = await torqueLine(page);
    assert.match(sampled, /SMC \[20\]'s τ1 chatters|chatters for .*SMC \[20\]/, sampled);
    assert.doesNotMatch(sampled, /sliding solution/);
    // The way back takes the button's place and the keyboard focus.
    const back = offer(page);
    assert.equal(await back.innerText(), 'Back to continuous time');
    await page.waitForFunction(() => document.activeElement?.classList.contains('offer'));

    n = await runs(page);
    await back.click();
    await finished(page, n);
    assert.equal(await tsInput(page).inputValue(), '0');
    assert.equal(linkParam(page, 'digital.ts'), null, 'the preset value leaves the permalink');
    assert.match(await torqueLine(page), /SMC \[20\] is drawn as its sliding solution/);
    assert.equal(await offer(page).innerText(), 'Sample the controllers at 1 kHz');
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('an embed offers it only when the student may change the sampling period', async () => {
    const plots = 'plots=torque1&schemes=smc';
    const closed = await openPage(env.context, `${env.base}?embed=1&${plots}&controls=direct.k`);
    assert.match(await torqueLine(closed), /sliding solution/);
    assert.equal(await closed.locator('button.offer').count(), 0, 'not allowed by controls=');
    const locked = await openPage(env.context, `${env.base}?embed=1&${plots}&controls=digital.ts&locked=digital.ts`);
    assert.equal(await locked.locator('button.offer').count(), 0, 'locked');
    const open = await openPage(env.context, `${env.base}?embed=1&${plots}&controls=digital.ts`);
    assert.equal(await offer(open).count(), 1, 'allowed');
    for (const p of [closed, locked, open]) {
      assert.deepEqual(p.errors, []);
      await p.close();
    }
  });
});
