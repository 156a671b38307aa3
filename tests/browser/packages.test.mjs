// The course packages (scripts/course-packages.mjs) as an LMS meets them, built
// from www/ the way `npm run build` builds them from dist/: the zips' manifests, the
// same bytes from two builds, and the lesson barrier-or-gain walked inside each.
// SCORM 1.2 and 2004: the package's content served on its own and launched in a
// parent page hosting a real SCORM runtime (scorm-again, pinned), which records the
// status, the score and the suspend data; a second session resumes from that
// suspend data where the student left and completes the lesson. cmi5: the package
// launched as an LMS launches it, against a small record store started here, on
// another origin, which checks every statement with an xAPI validator
// (@learninglocker/xapi-validation) and keeps the state a second launch resumes.
import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { createServer } from 'node:http';
import { copyFileSync, mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { unzipSync } from 'fflate';
import xapiValidation from '@learninglocker/xapi-validation';
import { serve } from '../../scripts/serve.mjs';
import { coursePackages, readLessons, siteFiles } from '../../scripts/course-packages.mjs';
import { repo, start, setField } from './harness.mjs';

const LESSON = 'barrier-or-gain';
const validateStatement = xapiValidation.default;

/** The files of the zip at `file`, { path: bytes }. */
const unzip = (file) => unzipSync(readFileSync(file));

/** Writes the files of the zip at `file` under `dir`. */
function extract(file, dir) {
  for (const [path, bytes] of Object.entries(unzip(file))) {
    mkdirSync(dirname(join(dir, path)), { recursive: true });
    writeFileSync(join(dir, path), bytes);
  }
}

/** Waits until `ok()` holds (polled), failing with `what` after a minute. */
async function until(what, ok) {
  for (let i = 0; i < 600 && !(await ok()); i++) await new Promise((r) => setTimeout(r, 100));
  assert.ok(await ok(), `waited for ${what}`);
}

/** The playground's frame in `page` (inside the launcher's), once its runs are done. */
async function playground(page) {
  const isIt = (f) => f.url().includes('/index.html?') && new URL(f.url()).searchParams.get('lesson') === LESSON;
  await until('the playground\'s frame', () => page.frames().some(isIt));
  const frame = page.frames().find(isIt);
  await frame.waitForFunction(() => document.body.dataset.state === 'done', null, { timeout: 120_000 });
  return frame;
}

/** Answers the question of the step shown: a number, or the option `option`. */
async function answer(frame, { number, option }) {
  if (number !== undefined) await frame.locator('#lesson-number').fill(number);
  else await frame.locator('.lesson-option input').nth(option).check();
  await frame.locator('#lesson-question button[type=submit]').click();
  await frame.waitForFunction(() => /^Right/.test(document.getElementById('lesson-feedback').textContent));
}

/** The lesson's first step: its question answered right, then on to the next step. */
async function firstStep(frame) {
  await answer(frame, { number: '2.95' });
  await frame.locator('#lesson-next').click();
  await frame.waitForFunction(() => document.getElementById('lesson-count').textContent === 'Step 2 of 4');
}

/** The lesson's second to last steps: a choice, δ matched for the check, a choice. */
async function finishLesson(frame) {
  await answer(frame, { option: 1 });
  await frame.locator('#lesson-next').click();
  await setField(frame, 'task.delta', '0.2071,0.2029');
  await frame.waitForFunction(() => /^Done: /.test(document.getElementById('lesson-result').textContent), null, { timeout: 120_000 });
  await frame.locator('#lesson-next').click();
  await answer(frame, { option: 0 });
}

describe('course packages', () => {
  let env;
  let work;
  let built;
  before(async () => {
    env = await start();
    work = mkdtempSync(join(tmpdir(), 'els-packages-'));
    const site = siteFiles({ '': join(repo, 'www'), 'scenarios/': join(repo, 'scenarios'), 'lessons/': join(repo, 'lessons'), 'docs/': join(repo, 'docs') });
    built = coursePackages(site, readLessons(join(repo, 'lessons')), join(work, 'packages'));
    // A second build of one lesson, for the bytes.
    coursePackages(site, readLessons(join(repo, 'lessons')).filter((l) => l.name === LESSON), join(work, 'again'));
  });
  after(async () => {
    await env.close();
    rmSync(work, { recursive: true, force: true });
  });

  test('three packages per lesson, each with its manifest listing what it holds, the same bytes from two builds', () => {
    const lessons = readLessons(join(repo, 'lessons'));
    assert.deepEqual(built.map((b) => b.file.slice(join(work, 'packages').length + 1)).sort(),
      lessons.flatMap((l) => ['cmi5', 'scorm12', 'scorm2004'].map((k) => `${l.name}-${k}.zip`)).sort());
    for (const kind of ['scorm12', 'scorm2004', 'cmi5']) {
      const name = `${LESSON}-${kind}.zip`;
      assert.ok(readFileSync(join(work, 'packages', name)).equals(readFileSync(join(work, 'again', name))), `${name}: the same bytes`);
      const files = unzip(join(work, 'packages', name));
      for (const path of ['index.html', 'js/main.js', 'pkg/els_playground_bg.wasm', 'pkg/els_explorer_bg.wasm', `lessons/${LESSON}.json`, 'scenarios/kappa-c.json', 'course/launcher.js']) {
        assert.ok(files[path], `${name} holds ${path}`);
      }
      assert.ok(!Object.keys(files).some((p) => /\.(br|gz)$|^examples\//.test(p)), `${name}: no compressed copies or examples`);
      const title = lessons.find((l) => l.name === LESSON).title;
      if (kind === 'cmi5') {
        const xml = new TextDecoder().decode(files['cmi5.xml']);
        assert.match(xml, /<courseStructure xmlns="https:\/\/w3id\.org\/xapi\/profiles\/cmi5\/v1\/CourseStructure\.xsd">/);
        assert.match(xml, new RegExp(`<au id="urn:els-playground:lesson:${LESSON}:au" moveOn="Completed" launchMethod="AnyWindow">`));
        assert.ok(xml.includes(`<title><langstring lang="en-US">${title}</langstring></title>`));
        const url = xml.match(/<url>([^<]+)<\/url>/)[1];
        assert.ok(files[url], `the AU's url ${url} is in the package`);
        assert.ok(!files['imsmanifest.xml']);
      } else {
        const xml = new TextDecoder().decode(files['imsmanifest.xml']);
        assert.match(xml, new RegExp(`<schemaversion>${kind === 'scorm12' ? '1\\.2' : '2004 4th Edition'}</schemaversion>`));
        assert.match(xml, kind === 'scorm12' ? /adlcp:scormtype="sco" href="course\/scorm\.html"/ : /adlcp:scormType="sco" href="course\/scorm\.html"/);
        const listed = [...xml.matchAll(/<file href="([^"]+)"\/>/g)].map((m) => m[1]);
        assert.deepEqual(listed, Object.keys(files).filter((p) => p !== 'imsmanifest.xml').sort());
        assert.match(new TextDecoder().decode(files['course/scorm.html']), new RegExp(`data-lesson="${LESSON}" data-scorm="${kind === 'scorm12' ? '1.2' : '2004'}"`));
      }
    }
  });

  for (const version of ['1.2', '2004']) {
    test(`SCORM ${version}: the runtime records the status, the score and the suspend data, and a second session resumes and completes`, async (t) => {
      const kind = version === '1.2' ? 'scorm12' : 'scorm2004';
      const root = join(work, kind);
      extract(join(work, 'packages', `${LESSON}-${kind}.zip`), root);
      // The LMS's page, on the package's origin (a SCORM runtime and its content share one).
      const runtime = version === '1.2' ? 'scorm12.min.js' : 'scorm2004.min.js';
      mkdirSync(join(root, 'lms'));
      copyFileSync(join(repo, 'node_modules/scorm-again/dist', runtime), join(root, 'lms', runtime));
      writeFileSync(join(root, 'lms/index.html'), `<!DOCTYPE html><html lang="en"><head><meta charset="utf-8"><title>LMS</title><link rel="icon" href="data:,"><script src="${runtime}"></script></head><body></body></html>`);
      const href = new TextDecoder().decode(unzip(join(work, 'packages', `${LESSON}-${kind}.zip`))['imsmanifest.xml']).match(/ href="(course\/[^"]+)"/)[1];
      const server = await serve(root, 0, '127.0.0.1', false);
      const base = `http://127.0.0.1:${server.address().port}/`;
      const apiName = version === '1.2' ? 'API' : 'API_1484_11';
      const cmi = version === '1.2'
        ? { status: 'cmi.core.lesson_status', raw: 'cmi.core.score.raw', location: 'cmi.core.lesson_location', exit: 'cmi.core.exit', time: 'cmi.core.session_time', entry: 'cmi.core.entry' }
        : { status: 'cmi.completion_status', raw: 'cmi.score.raw', location: 'cmi.location', exit: 'cmi.exit', time: 'cmi.session_time', entry: 'cmi.entry' };
      /** The LMS page with its runtime (loaded with `resume`, flattened CMI data), launching the SCO. */
      const openLms = async (resume) => {
        const page = await env.context.newPage();
        page.errors = [];
        page.on('pageerror', (e) => page.errors.push(e.message));
        page.on('console', (m) => { if (m.type() === 'error') page.errors.push(m.text()); });
        await page.goto(`${base}lms/index.html`);
        await page.evaluate(({ apiName, resume, src }) => {
          const api = apiName === 'API' ? new window.Scorm12API({ logLevel: 5 }) : new window.Scorm2004API({ logLevel: 5 });
          if (resume) api.loadFromFlattenedJSON(resume, '');
          // What the SCO sets, in order, write-only elements (exit, session time) included.
          window.sets = [];
          api.on(`${apiName === 'API' ? 'LMSSetValue' : 'SetValue'}.cmi.*`, (element, v) => { window.sets.push([element, v]); });
          window[apiName] = api;
          const frame = document.createElement('iframe');
          Object.assign(frame, { src, width: '1200', height: '900' });
          document.body.append(frame);
        }, { apiName, resume, src: `${base}${href}` });
        return page;
      };
      // The runtime's value of the element `path` (a dotted CMI path), read from its data model.
      const value = (page, path) => page.evaluate(([name, p]) => String(p.split('.').slice(1).reduce((o, k) => o?.[k], window[name].cmi) ?? ''), [apiName, path]);
      const waitValue = (page, path, test) => page.waitForFunction(([name, p, re]) => new RegExp(re).test(String(p.split('.').slice(1).reduce((o, k) => o?.[k], window[name].cmi) ?? '')), [apiName, path, test.source], { timeout: 120_000 });

      /** The values the SCO set for `element`, in order. */
      const setsOf = (page, element) => page.evaluate((e) => window.sets.filter(([k]) => k === e).map(([, v]) => v), element);

      // First session: one question answered right, the next step shown, then the student leaves.
      const first = await openLms(null);
      let frame = await playground(first);
      assert.equal(await frame.locator('#lesson-count').innerText(), 'Step 1 of 4');
      await waitValue(first, cmi.status, /^incomplete$/);
      await firstStep(frame);
      await waitValue(first, cmi.raw, /^25$/);
      await waitValue(first, 'cmi.suspend_data', /"step":1,"answered":\[0\]/);
      const suspended = await value(first, 'cmi.suspend_data');
      t.diagnostic(`suspend data: ${suspended.length} characters`);
      const state = JSON.parse(suspended);
      assert.equal(state.format, 'els-playground-state');
      assert.deepEqual(state.lesson, { name: LESSON, step: 1, answered: [0], passed: [] });
      assert.equal(await value(first, cmi.location), '1');
      assert.equal(await first.locator('iframe').contentFrame().locator('#course-status').innerText(), `Your course records this lesson (SCORM ${version}): score 1 of 4.`);
      // Leaving the SCO: the session is suspended, timed and finished.
      await first.evaluate(() => document.querySelector('iframe').remove());
      await first.waitForFunction((name) => window[name].isTerminated(), apiName);
      assert.deepEqual(await setsOf(first, cmi.exit), ['suspend', 'suspend'], 'suspended from the start, and on leaving');
      assert.match((await setsOf(first, cmi.time)).at(-1), version === '1.2' ? /^\d{4}:\d{2}:\d{2}\.\d{2}$/ : /^PT\d+H\d+M\d+(\.\d+)?S$/);
      assert.deepEqual(first.errors, []);
      await first.close();

      // Second session, from the suspend data the runtime kept: the student is back
      // at step 2 with the first question answered, and completes the lesson.
      const second = await openLms({ [cmi.entry]: 'resume', 'cmi.suspend_data': suspended, [cmi.status]: 'incomplete', [cmi.raw]: '25' });
      frame = await playground(second);
      await frame.waitForFunction(() => /^Score: 1 of 4/.test(document.getElementById('lesson-score').textContent));
      assert.equal(await frame.locator('#lesson-count').innerText(), 'Step 2 of 4');
      // The state the SCO keeps after the resume is the one kept, byte for byte.
      await second.waitForFunction(() => window.sets.some(([k]) => k === 'cmi.suspend_data'));
      assert.equal((await setsOf(second, 'cmi.suspend_data'))[0], suspended);
      await finishLesson(frame);
      await waitValue(second, cmi.raw, /^100$/);
      // The fresh page's score (0) was never reported over the kept one.
      assert.deepEqual(await setsOf(second, cmi.raw), ['25', '50', '75', '100']);
      assert.equal(await value(second, cmi.status), 'completed');
      assert.equal(await second.locator('iframe').contentFrame().locator('#course-status').innerText(), `Your course records this lesson (SCORM ${version}): score 4 of 4, lesson complete.`);
      if (version === '2004') {
        assert.equal(await value(second, 'cmi.success_status'), 'passed');
        assert.equal(await value(second, 'cmi.score.scaled'), '1');
      }
      await waitValue(second, 'cmi.suspend_data', /"step":3/);
      assert.deepEqual(JSON.parse(await value(second, 'cmi.suspend_data')).lesson, { name: LESSON, step: 3, answered: [0, 1, 3], passed: [2] });
      assert.deepEqual(second.errors, []);
      await second.close();
      server.close();
    });
  }

  test('cmi5: launched as an LMS launches it, the statements are valid xAPI and cmi5, a second launch resumes and completes, a third sends no completion again', async () => {
    const root = join(work, 'cmi5');
    extract(join(work, 'packages', `${LESSON}-cmi5.zip`), root);
    const xml = readFileSync(join(root, 'cmi5.xml'), 'utf8');
    const auUrl = xml.match(/<url>([^<]+)<\/url>/)[1];
    const activityId = xml.match(/<au id="([^"]+)"/)[1];
    const server = await serve(root, 0, '127.0.0.1', false);
    const base = `http://127.0.0.1:${server.address().port}/`;

    // The record store, on another origin: a fetch URL per launch handing out its
    // token once, the launch data, the state resource (by agent, registration and
    // activity) and the statements, each checked; none may follow a terminated.
    const statements = [];
    const invalid = [];
    const states = new Map();
    const tokens = new Set();
    const fetched = new Set();
    const ended = new Set();
    const launchData = {
      contextTemplate: { extensions: { 'https://w3id.org/xapi/cmi5/context/extensions/sessionid': 'session-1' } },
      launchMode: 'Normal',
      moveOn: 'Completed',
      masteryScore: 0.75,
    };
    const lrs = createServer((req, res) => {
      const cors = { 'access-control-allow-origin': '*', 'access-control-allow-headers': 'Authorization, Content-Type, X-Experience-API-Version', 'access-control-allow-methods': 'GET, POST, PUT, OPTIONS' };
      const reply = (status, body) => {
        res.writeHead(status, { ...cors, 'content-type': 'application/json' });
        res.end(body === undefined ? '' : JSON.stringify(body));
      };
      const chunks = [];
      req.on('data', (c) => chunks.push(c));
      req.on('end', () => {
        const url = new URL(req.url, 'http://lrs');
        if (req.method === 'OPTIONS') return reply(204);
        if (url.pathname === '/fetch' && req.method === 'POST') {
          const launchNo = url.searchParams.get('launch');
          if (fetched.has(launchNo)) return reply(200, { 'error-code': '1', 'error-text': 'this fetch URL was used' });
          fetched.add(launchNo);
          const token = Buffer.from(`launch:${launchNo}`).toString('base64');
          tokens.add(token);
          return reply(200, { 'auth-token': token });
        }
        const auth = req.headers.authorization?.replace(/^Basic /, '');
        if (!tokens.has(auth) || req.headers['x-experience-api-version'] !== '1.0.3') return reply(401, { message: 'no token or no xAPI version' });
        if (url.pathname === '/xapi/activities/state') {
          const key = ['stateId', 'registration', 'activityId', 'agent'].map((k) => url.searchParams.get(k)).join(' ');
          if (url.searchParams.get('stateId') === 'LMS.LaunchData') return reply(200, launchData);
          if (req.method === 'PUT') {
            states.set(key, Buffer.concat(chunks).toString());
            return reply(204);
          }
          return states.has(key) ? reply(200, JSON.parse(states.get(key))) : reply(404, { message: 'no such state' });
        }
        if (url.pathname === '/xapi/statements' && req.method === 'POST') {
          const statement = JSON.parse(Buffer.concat(chunks).toString());
          const warnings = validateStatement(statement).map((w) => `${w.path.join('.')}: ${w.message}`);
          if (ended.has(auth)) warnings.push('a statement after terminated');
          if (warnings.length) invalid.push({ statement, warnings });
          if (statement.verb.id === 'http://adlnet.gov/expapi/verbs/terminated') ended.add(auth);
          statements.push(statement);
          return reply(200, [`stored-${statements.length}`]);
        }
        return reply(404, { message: 'not here' });
      });
    });
    await new Promise((ok) => lrs.listen(0, '127.0.0.1', ok));
    const lrsBase = `http://127.0.0.1:${lrs.address().port}`;
    const actor = { objectType: 'Agent', name: 'A student', account: { homePage: 'http://lms.test', name: 'student-1' } };
    const registration = '6b0e3b7e-2c5c-4e3a-9d3e-8f1f5c2a7d10';
    let launches = 0;
    const launch = () => `${base}${auUrl}?${new URLSearchParams({ endpoint: `${lrsBase}/xapi/`, fetch: `${lrsBase}/fetch?launch=${++launches}`, actor: JSON.stringify(actor), registration, activityId })}`;
    const open = async () => {
      const page = await env.context.newPage();
      page.errors = [];
      page.on('pageerror', (e) => page.errors.push(e.message));
      // The record store's 404 for a state not kept yet is its answer, not an error.
      page.on('console', (m) => { if (m.type() === 'error' && !m.location().url.startsWith(`${lrsBase}/xapi/activities/state?`)) page.errors.push(`${m.text()} (${m.location().url})`); });
      await page.goto(launch());
      return page;
    };
    const verbs = () => statements.map((s) => s.verb.display['en-US']);
    const kept = () => JSON.parse(states.get(['https://w3id.org/xapi/els-playground/state', registration, activityId, JSON.stringify(actor)].join(' ')) ?? 'null');

    // First launch: one question answered right, the next step shown, then the student leaves.
    const first = await open();
    let frame = await playground(first);
    await firstStep(frame);
    await until('the kept state with the answer', () => kept()?.saved?.lesson?.step === 1);
    assert.deepEqual(kept(), { saved: kept().saved, completed: false });
    assert.deepEqual(kept().saved.lesson, { name: LESSON, step: 1, answered: [0], passed: [] });
    await first.goto('about:blank');
    await until('terminated', () => verbs().includes('terminated'));
    assert.deepEqual(verbs(), ['initialized', 'terminated']);
    assert.deepEqual(first.errors, []);
    await first.close();

    // Second launch of the same registration: resumed at step 2, then completed.
    const second = await open();
    frame = await playground(second);
    await frame.waitForFunction(() => /^Score: 1 of 4/.test(document.getElementById('lesson-score').textContent));
    assert.equal(await frame.locator('#lesson-count').innerText(), 'Step 2 of 4');
    await finishLesson(frame);
    await until('passed', () => verbs().includes('passed'));
    await until('the kept state, completed', () => kept()?.completed && kept().saved.lesson.step === 3);
    assert.deepEqual(kept().saved.lesson, { name: LESSON, step: 3, answered: [0, 1, 3], passed: [2] });
    await second.goto('about:blank');
    await until('the second terminated', () => verbs().length === 6);
    assert.deepEqual(verbs(), ['initialized', 'terminated', 'initialized', 'completed', 'passed', 'terminated']);

    // Third launch: the lesson as completed, and no second completed or passed.
    const third = await open();
    frame = await playground(third);
    await frame.waitForFunction(() => /^Score: 4 of 4 — lesson complete/.test(document.getElementById('lesson-score').textContent));
    await third.goto('about:blank');
    await until('the third terminated', () => verbs().length === 8);
    assert.deepEqual(verbs().slice(6), ['initialized', 'terminated']);

    assert.deepEqual(invalid, []);
    for (const s of statements) {
      assert.deepEqual(s.actor, actor);
      assert.equal(s.object.id, activityId);
      assert.equal(s.context.registration, registration);
      assert.equal(s.context.extensions['https://w3id.org/xapi/cmi5/context/extensions/sessionid'], 'session-1');
      assert.ok(s.context.contextActivities.category.some((c) => c.id === 'https://w3id.org/xapi/cmi5/context/categories/cmi5'), `${s.verb.id}: the cmi5 category`);
    }
    const passed = statements.find((s) => s.verb.id === 'http://adlnet.gov/expapi/verbs/passed');
    assert.deepEqual(passed.result.score, { scaled: 1, raw: 4, min: 0, max: 4 });
    assert.equal(passed.result.success, true);
    assert.equal(passed.context.extensions['https://w3id.org/xapi/cmi5/context/extensions/masteryscore'], 0.75);
    assert.ok(passed.context.contextActivities.category.some((c) => c.id === 'https://w3id.org/xapi/cmi5/context/categories/moveon'));
    const completed = statements.find((s) => s.verb.id === 'http://adlnet.gov/expapi/verbs/completed');
    assert.equal(completed.result.completion, true);
    assert.match(completed.result.duration, /^PT\d+(\.\d+)?S$/);
    // A launch whose fetch URL was used already records nothing.
    const reused = await env.context.newPage();
    await reused.goto(`${base}${auUrl}?${new URLSearchParams({ endpoint: `${lrsBase}/xapi/`, fetch: `${lrsBase}/fetch?launch=1`, actor: JSON.stringify(actor), registration, activityId })}`);
    await reused.waitForFunction(() => /could not start \(the fetch URL gave no token/.test(document.getElementById('course-status').textContent));
    await reused.close();
    // A statement the validator refuses is caught: the check can fail.
    assert.notDeepEqual(validateStatement({ ...passed, verb: { id: 'passed' } }), []);
    assert.deepEqual([...second.errors, ...third.errors], []);
    await Promise.all([second.close(), third.close()]);
    lrs.close();
    server.close();
  });
});
