// The lesson mode, embedded in a parent page on another origin: the lesson
// barrier-or-gain walked end to end (its step events, a wrong then a right answer
// of a number and of a choice question, a check that fails as set up and passes
// once the student changes δ, the score events up to the lesson complete), its
// progress in the saved state and resumed from it in a fresh frame, and a missing
// lesson said in words while the page opens as usual.
import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { start, openPage, openParent, setField } from './harness.mjs';

describe('lesson mode', () => {
  let env;
  before(async () => { env = await start(); });
  after(async () => { await env.close(); });

  test('a lesson walked end to end: steps, answers, a check failing then passing, the score', async () => {
    const api = await openParent(env, 'embed=1&lesson=barrier-or-gain');
    const { frame, count } = api;
    // An event as the frame posted it, without the origin the parent received it from.
    const waitFor = async (type, after) => {
      const { origin, ...event } = await api.waitFor(type, after);
      assert.equal(origin, new URL(env.base).origin);
      return event;
    };
    assert.deepEqual(await waitFor('els-playground:lesson-step'), { type: 'els-playground:lesson-step', index: 0, title: 'Two laws, one difference' });
    assert.deepEqual(await waitFor('els-playground:lesson-score'), { type: 'els-playground:lesson-score', score: 0, max: 4, completed: false });
    assert.equal(await frame.locator('#lesson-title').innerText(), 'Barrier or gain? The matched-gain control');
    assert.equal(await frame.locator('#lesson-count').innerText(), 'Step 1 of 4');
    // The step's set-up: kappa-c with the direct law and DAMWOOC, two error charts.
    assert.deepEqual(await frame.locator('#scheme-toggles input:checked').evaluateAll((xs) => xs.map((x) => x.value)), ['direct', 'damwooc']);
    assert.equal(await frame.locator('figure.plot').count(), 2);
    // Every control is the student's here: they sit beside the lesson, as on the page.
    const [controls, panel] = await Promise.all(['#controls', '#lesson'].map((s) => frame.locator(s).boundingBox()));
    assert.ok(controls.x + controls.width <= panel.x, `the controls (${JSON.stringify(controls)}) beside the lesson (${JSON.stringify(panel)})`);

    // A number question: wrong, then right.
    let n = await count();
    await frame.locator('#lesson-number').fill('2');
    await frame.locator('#lesson-question button[type=submit]').click();
    assert.deepEqual(await waitFor('els-playground:lesson-answer', n), { type: 'els-playground:lesson-answer', step: 0, correct: false, answer: '2' });
    assert.match(await frame.locator('#lesson-feedback').innerText(), /^Not quite: 2 rad·s is not within 3 % of what the run shows\. Hint: /);
    n = await count();
    await frame.locator('#lesson-number').fill('2.95');
    await frame.locator('#lesson-question button[type=submit]').click();
    assert.equal((await waitFor('els-playground:lesson-answer', n)).correct, true);
    assert.deepEqual(await waitFor('els-playground:lesson-score', n), { type: 'els-playground:lesson-score', score: 1, max: 4, completed: false });
    assert.match(await frame.locator('#lesson-feedback').innerText(), /^Right: the run shows 2\.95 rad·s\. Keep this number/);

    // A choice question: wrong, then right.
    n = await count();
    await frame.locator('#lesson-next').click();
    assert.equal((await waitFor('els-playground:lesson-step', n)).index, 1);
    await frame.locator('.lesson-option input').nth(0).check();
    await frame.locator('#lesson-question button[type=submit]').click();
    assert.equal((await waitFor('els-playground:lesson-answer', n)).correct, false);
    n = await count();
    await frame.locator('.lesson-option input').nth(1).check();
    await frame.locator('#lesson-question button[type=submit]').click();
    assert.deepEqual(await waitFor('els-playground:lesson-answer', n), { type: 'els-playground:lesson-answer', step: 1, correct: true, answer: '1' });

    // The check fails as set up (DAMWOOC alone, δ = 0.3) and passes once δ is matched.
    n = await count();
    await frame.locator('#lesson-next').click();
    assert.equal((await waitFor('els-playground:lesson-step', n)).index, 2);
    const failing = await waitFor('els-playground:lesson-check', n);
    assert.equal(failing.passed, false);
    assert.match(failing.words, /^DAMWOOC's IAE \(integrated absolute error\) of joint 1 is 2\.03 rad·s; the goal asks between 2\.86 and 3\.04 rad·s\./);
    assert.match(await frame.locator('#lesson-result').innerText(), /^Not yet: .* Hint: A lower δ/);
    n = await count();
    await setField(frame, 'task.delta', '0.2071,0.2029');
    const passing = await api.parent.waitForFunction((k) => window.events.slice(k).find((e) => e.type === 'els-playground:lesson-check' && e.passed), n, { timeout: 120_000 }).then((h) => h.jsonValue());
    assert.match(passing.words, /^DAMWOOC ran the 40 s\. DAMWOOC's IAE \(integrated absolute error\) of joint 1 is 2\.92 rad·s, between 2\.86 and 3\.04 rad·s as the goal asks\./);
    assert.match(await frame.locator('#lesson-result').innerText(), /^Done: /);
    assert.equal((await waitFor('els-playground:lesson-score', n)).score, 3);

    // The last step keeps the page as the student left it; its answer completes the lesson.
    n = await count();
    await frame.locator('#lesson-next').click();
    assert.deepEqual(await waitFor('els-playground:lesson-step', n), { type: 'els-playground:lesson-step', index: 3, title: 'What the control shows' });
    assert.equal(await frame.locator('#lesson-next').isDisabled(), true);
    await frame.locator('.lesson-option input').nth(0).check();
    await frame.locator('#lesson-question button[type=submit]').click();
    assert.deepEqual(await waitFor('els-playground:lesson-score', n), { type: 'els-playground:lesson-score', score: 4, max: 4, completed: true });
    assert.match(await frame.locator('#lesson-score').innerText(), /Score: 4 of 4/);

    // The saved state holds the lesson's progress; a fresh frame resumes from it.
    const { saved, metrics } = await api.state();
    assert.deepEqual(saved.lesson, { name: 'barrier-or-gain', step: 3, answered: [0, 1, 3], passed: [2] });
    assert.equal(saved.fields['task.delta'], '0.2071,0.2029');
    const fresh = await openParent(env, 'embed=1&lesson=barrier-or-gain');
    const k = await fresh.count();
    await fresh.send({ type: 'els-playground:set-state', state: saved, id: 'resume' });
    assert.equal((await fresh.waitFor('els-playground:state-restored', k)).id, 'resume');
    assert.deepEqual((await fresh.waitFor('els-playground:lesson-step', k)).index, 3);
    const resumed = await fresh.waitFor('els-playground:lesson-score', k);
    assert.deepEqual([resumed.score, resumed.max, resumed.completed], [4, 4, true]);
    const finished = await fresh.waitFor('els-playground:run-finished', k);
    assert.equal(JSON.stringify(finished.metrics), JSON.stringify(metrics));
    assert.equal(await fresh.frame.locator('#lesson-count').innerText(), 'Step 4 of 4');
    assert.match(await fresh.frame.locator('#lesson-score').innerText(), /Score: 4 of 4/);
    assert.deepEqual((await fresh.state()).saved, saved);
    // Progress of another lesson is refused by name.
    const j = await fresh.count();
    await fresh.send({ type: 'els-playground:set-state', state: { ...saved, lesson: { ...saved.lesson, name: 'sampling' } } });
    assert.match((await fresh.waitFor('els-playground:error', j)).message, /lesson "sampling": this page shows the lesson "barrier-or-gain"$/);
    assert.deepEqual(api.parent.errors, []);
    assert.deepEqual(fresh.parent.errors, []);
    await Promise.all([api.parent.close(), fresh.parent.close()]);
  });

  test('a locked field holds, and a missing lesson is said in words while the page opens', async () => {
    const page = await openPage(env.context, `${env.base}?lesson=printed-parameters`);
    await page.locator('#lesson-next').click();
    await page.locator('#lesson-next').click();
    await page.waitForFunction(() => document.body.dataset.state === 'done');
    const kappa = page.locator('.field[data-path="task.kappa_c"]');
    assert.equal(await kappa.getAttribute('class'), 'field locked');
    assert.equal(await kappa.locator('input').first().isDisabled(), true);
    assert.deepEqual(page.errors, []);
    await page.close();
    const missing = await openPage(env.context, `${env.base}?lesson=no-such-lesson`);
    assert.match(await missing.locator('#lesson').innerText(), /^The lesson “no-such-lesson” could not be fetched \(the server answered 404\); the playground opens as usual\.$/);
    assert.equal(await missing.locator('#statuses li').count(), 3, 'the page runs its opening preset');
    await missing.close();
  });
});
