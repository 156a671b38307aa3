// The claims panel in headless Debian chromium: its verdicts and its claims.json
// against `els claims` for the same seed count, a seed count out of range refused
// with the field named, Stop, the results accessible (axe-core, light and dark)
// and within a phone's width, a run's link loading that run into the main view,
// and an embed showing the panel only when asked.
import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { start, openPage, finished, runs, repo } from './harness.mjs';

const els = join(repo, 'target/release/els');
const AXE = readFileSync(join(repo, 'node_modules/axe-core/axe.min.js'), 'utf8');
/** Two seeds: every check has a run with a seed other than the presets' own. */
const SEEDS = '2';

/** The claims panel, built (its section is inert until its script has loaded). */
async function openPanel(page) {
  await page.locator('#claims-section').scrollIntoViewIfNeeded();
  await page.waitForFunction(() => !document.getElementById('claims-section').inert, null, { timeout: 60_000 });
}

/** The rows of a CSV text, quoted fields read. */
function csvRows(text) {
  const rows = [];
  let row = [];
  let cell = '';
  let quoted = false;
  for (let i = 0; i < text.length; i++) {
    const c = text[i];
    if (quoted) {
      if (c === '"' && text[i + 1] === '"') cell += text[++i];
      else if (c === '"') quoted = false;
      else cell += c;
    } else if (c === '"') quoted = true;
    else if (c === ',') { row.push(cell); cell = ''; }
    else if (c === '\n') { row.push(cell); rows.push(row); row = []; cell = ''; }
    else cell += c;
  }
  return rows;
}

const settled = (page) => page.waitForFunction(
  () => ['done', 'stopped', 'failed'].includes(document.getElementById('claims-section').dataset.state), null, { timeout: 240_000 });

describe('claims panel', () => {
  let context, base, close, page, cli, csv;
  before(async () => {
    ({ context, base, close } = await start());
    if (!existsSync(els)) execFileSync('cargo', ['build', '--release', '--bin', 'els'], { cwd: repo, stdio: 'pipe' });
    const out = mkdtempSync(join(tmpdir(), 'els-claims-'));
    execFileSync(els, ['claims', '--seeds', SEEDS, '--out', out], { stdio: 'pipe' });
    cli = readFileSync(join(out, 'claims.json'), 'utf8');
    csv = readFileSync(join(out, 'claims.csv'), 'utf8');
    page = await openPage(context, base);
    await openPanel(page);
  });
  after(() => close());

  test('an embed shows the panel only when plots= names it', async () => {
    for (const [plots, hidden] of [['tracking1', true], ['tracking1,claims', false]]) {
      const embed = await openPage(context, `${base}?embed=1&plots=${plots}`);
      assert.equal(await embed.locator('#claims-section').isHidden(), hidden, plots);
      await embed.close();
    }
  });

  test('a seed count out of range is refused, naming the field and its range', async () => {
    for (const text of ['0', '2.5', 'many', '101']) {
      await page.fill('#claims-seeds', text);
      await page.click('#claims-run');
      assert.match(await page.locator('#claims-error').innerText(), /^Noise seeds per check.*must be a whole number from 1 to 100$/, text);
      assert.equal(await page.locator('#claims-section').getAttribute('data-state'), 'idle', `${text} starts no run`);
    }
  });

  test('Stop stops the check and shows no verdict', async () => {
    await page.fill('#claims-seeds', '1');
    await page.click('#claims-run');
    await page.click('#claims-stop');
    await settled(page);
    assert.equal(await page.locator('#claims-section').getAttribute('data-state'), 'stopped');
    assert.match(await page.locator('#claims-state').innerText(), /^Stopped after \d+ of 16 runs .*none is shown/);
    assert.equal(await page.locator('#claims-result [data-check]').count(), 0);
  });

  test('the verdicts, evidence and claims.json are those of els claims for the same seeds', async () => {
    await page.fill('#claims-seeds', SEEDS);
    // A second click supersedes the first check (its verdicts are never shown).
    await page.click('#claims-run');
    await page.waitForFunction(() => /^Ran [1-9]/.test(document.getElementById('claims-state').textContent), null, { timeout: 120_000 });
    await page.click('#claims-run');
    await settled(page);
    assert.equal(await page.locator('#claims-section').getAttribute('data-state'), 'done', await page.locator('#claims-error').innerText());
    const { ms, runs: ran } = await page.evaluate(() => window.__elsClaims);
    console.log(`claims, ${SEEDS} seeds: ${ran} runs in ${(ms / 1000).toFixed(1)} s`);

    const expected = JSON.parse(cli);
    const want = expected.claims.flatMap((c) => c.checks.map((k) => [c.id, k.check, k.reading_words]));
    const shown = await page.$$eval('#claims-result [data-check]', (items) => items.map((li) => [
      li.closest('[data-claim]').dataset.claim, li.dataset.check, li.querySelector('.verdict').textContent]));
    assert.deepEqual(shown, want, 'each check with its verdict, in order');
    assert.ok(want.some(([, , words]) => words === 'refuted') && want.some(([, , words]) => words.startsWith('observed')),
      'the checks have verdicts of more than one kind');
    // Each claim's words, each check's evidence, a link per run.
    const evidence = new Map(csvRows(csv).slice(1).map((row) => [row[0], row.at(-1)]));
    assert.equal(evidence.size, want.length);
    for (const claim of expected.claims) {
      const item = page.locator(`#claims-result [data-claim="${claim.id}"]`);
      assert.match(await item.locator('blockquote').innerText(), new RegExp(claim.statement.slice(0, 30).replace(/[.*+?^${}()|[\]\\]/g, '\\$&')));
      for (const check of claim.checks) {
        const li = item.locator(`[data-check="${check.check}"]`);
        const text = await li.innerText();
        assert.ok(text.includes(`Evidence: ${evidence.get(check.check)}.`), `${check.check}: the evidence of claims.csv`);
        assert.match(text, new RegExp(`Evidence: runs ${check.runs.length}; reached the horizon ${check.runs.filter((r) => r.status === 'ok').length}`));
        assert.equal(await li.locator('.claim-runs a').count(), check.runs.length, `${check.check}: a link per run`);
      }
    }
    const download = page.waitForEvent('download');
    await page.locator('#claims-result button', { hasText: 'claims.json' }).click();
    assert.equal(readFileSync(await (await download).path(), 'utf8'), cli, 'claims.json byte for byte as els claims writes it');
    assert.deepEqual(page.errors, []);
  });

  test('the results have no axe-core violation, light and dark, and fit a phone\'s width', async () => {
    await page.locator('[data-check="C1.1"] summary').click();
    await page.evaluate(AXE);
    for (const colorScheme of ['light', 'dark']) {
      await page.emulateMedia({ colorScheme });
      const violations = await page.evaluate(async () => (await window.axe.run('#claims-section')).violations
        .map((v) => `${v.id} (${v.impact}): ${v.nodes.slice(0, 3).map((n) => n.target.join(' ')).join('; ')}`));
      assert.deepEqual(violations, [], colorScheme);
    }
    await page.emulateMedia({ colorScheme: 'light' });
    await page.setViewportSize({ width: 390, height: 844 });
    const wide = await page.$$eval('#claims-section *', (all) => all.filter((e) => e.getBoundingClientRect().right > 391).map((e) => e.tagName + (e.id ? `#${e.id}` : '')));
    assert.deepEqual(wide.slice(0, 5), [], 'nothing in the panel is wider than the phone');
    await page.setViewportSize({ width: 1400, height: 1000 });
    await page.locator('[data-check="C1.1"] summary').click();
  });

  test('a run\'s link loads it into the main view: its preset, scheme, seed and horizon', async () => {
    const link = page.locator('[data-check="C2.2"] .claim-runs a', { hasText: 'kappa-c, indirect, seed 2, 400 s' });
    await page.locator('[data-check="C2.2"] summary').click();
    const before = await runs(page);
    await link.click();
    await finished(page, before);
    const hash = new URLSearchParams((await page.evaluate(() => location.hash)).slice(1));
    assert.equal(hash.get('preset'), 'kappa-c');
    assert.equal(hash.get('schemes'), 'indirect');
    assert.equal(await page.inputValue('#preset'), 'kappa-c');
    const field = (path) => page.locator(`.field[data-path="${path}"] input[type=text]`).first().inputValue();
    assert.equal(await field('disturbance.seed'), '2');
    assert.equal(await field('sim.t_f'), '400');
    const checked = await page.$$eval('#scheme-toggles input[type=checkbox]:checked', (boxes) => boxes.map((b) => b.value));
    assert.deepEqual(checked, ['indirect']);
    // The main view's run ends as the claims' run did.
    const words = (await link.locator('xpath=..').innerText()).split(': ').slice(1).join(': ');
    assert.match(await page.locator('#statuses').innerText(), new RegExp(words.replace(/[.*+?^${}()|[\]\\]/g, '\\$&')));

    // A run of a reading the page has no preset for: the nearest preset with its fields changed.
    const tight = page.locator('[data-check="C8.2"] .claim-runs a', { hasText: 'tight-bound, damwooc, seed 2' });
    await page.locator('[data-check="C8.2"] summary').click();
    assert.match(await tight.getAttribute('title'), /^Opens the preset paper-printed with damwooc alone, changing .*κ_c.*; .*noise/);
    const next = await runs(page);
    await tight.click();
    await finished(page, next);
    assert.equal(await page.inputValue('#preset'), 'paper-printed');
    assert.deepEqual([await field('disturbance.seed'), await page.locator('.field[data-path="task.kappa_c"] input[type=text]').evaluateAll((i) => i.map((x) => x.value))],
      ['2', ['1.03', '1.03']]);
    assert.deepEqual(page.errors, []);
  });
});
