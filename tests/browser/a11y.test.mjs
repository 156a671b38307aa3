// Accessibility in headless Debian chromium: axe-core (pinned in package.json) finds
// no violation on the default page, an embed, the dark theme, the phone layout, a
// lesson (alone on a phone, and embedded at a step with a check), and the
// robustness panel and the map with their results.
import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { start, finished, repo } from './harness.mjs';

const AXE = readFileSync(join(repo, 'node_modules/axe-core/axe.min.js'), 'utf8');

const CASES = [
  { name: 'the default page', url: '' },
  { name: 'an embed', url: '?embed=1&plots=tracking1,error1,metrics,status&controls=direct.k,schemes&locked=task.kappa_c' },
  { name: 'the dark theme', url: '', dark: true },
  { name: 'the phone layout', url: '', phone: true },
  { name: 'the phone layout in the dark theme, fields open', url: '', phone: true, dark: true, sheet: true },
  { name: 'a lesson on the phone, a question shown', url: '?lesson=printed-parameters', phone: true },
  { name: 'an embedded lesson with a check', url: '?embed=1&lesson=sampling', lessonStep: 3 },
  // An ensemble's bands and table and a map, run from the link.
  { name: 'the robustness panel and the map with results', url: '#preset=gentle-start&schemes=direct,smc&sim.t_f=1&ensemble=seeds%3D4%3Bplant%3D10%25&map=vary%3Dtask.q0%5B0%5D%3D0.05%3A0.3%3A4%3Bvary%3Ddirect.k%3D4%3A64%3A4%3Alog%3Bscheme%3Ddirect%3Bmetric%3Diae%3Bseeds%3D1', explorer: true },
];

describe('accessibility (axe-core)', () => {
  let env;
  before(async () => { env = await start(); });
  after(async () => { await env.close(); });

  for (const c of CASES) {
    test(`${c.name} has no axe-core violation`, async () => {
      const page = await env.context.newPage();
      if (c.phone) await page.setViewportSize({ width: 390, height: 844 });
      if (c.dark) await page.emulateMedia({ colorScheme: 'dark' });
      await page.goto(env.base + c.url);
      await finished(page, 0);
      if (c.sheet) await page.locator('#open-controls').click();
      if (c.lessonStep) {
        for (let i = 0; i < c.lessonStep; i++) await page.locator('#lesson-next').click();
        await page.waitForFunction(() => document.getElementById('lesson-check').dataset.passed !== undefined, null, { timeout: 120_000 });
      }
      if (c.explorer) {
        await page.waitForFunction(() => ['ens-section', 'map-section'].every((id) => document.getElementById(id).dataset.state === 'done'), null, { timeout: 120_000 });
      }
      // Evaluated through the debugging protocol, so the page's script policy holds.
      await page.evaluate(AXE);
      const violations = await page.evaluate(async () => (await window.axe.run(document)).violations
        .map((v) => `${v.id} (${v.impact}): ${v.nodes.slice(0, 3).map((n) => n.target.join(' ')).join('; ')}`));
      assert.deepEqual(violations, []);
      await page.close();
    });
  }
});
