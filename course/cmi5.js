// The cmi5 launcher (an assignable unit): reads the launch link's endpoint, fetch
// URL, actor, registration and activityId, takes the session's token from the fetch
// URL and the LMS's launch data from the record store, frames the lesson
// (launcher.js) and sends the cmi5 statements: initialized; completed and passed
// (with the score) once the lesson is complete, once per registration, in the
// Normal launch mode; and terminated when the page is left. The student's whole
// saved state is kept in the record store's state resource (stateId below), with
// whether the lesson was completed, and a later launch of the same registration
// resumes from it. Without a launch link the lesson runs and nothing is recorded.
import { frameLesson, say, scaled } from './launcher.js';

const XAPI_VERSION = '1.0.3';
const STATE_ID = 'https://w3id.org/xapi/els-playground/state';
const CMI5 = 'https://w3id.org/xapi/cmi5/context/categories/cmi5';
const MOVE_ON = 'https://w3id.org/xapi/cmi5/context/categories/moveon';
const MASTERY = 'https://w3id.org/xapi/cmi5/context/extensions/masteryscore';
const VERBS = Object.fromEntries(['initialized', 'completed', 'passed', 'terminated']
  .map((v) => [v, { id: `http://adlnet.gov/expapi/verbs/${v}`, display: { 'en-US': v } }]));
/** How long the launch may wait for the record store before the lesson runs without it. */
const TIMEOUT_MS = 15_000;

/** An ISO 8601 duration of `ms` milliseconds, as xAPI results carry it. */
const duration = (ms) => `PT${(Math.round(ms / 10) / 100).toFixed(2)}S`;

/** The launch link's parameters, or null with what is missing or malformed said. */
function launchParameters() {
  const q = new URLSearchParams(location.search);
  const names = ['endpoint', 'fetch', 'actor', 'registration', 'activityId'];
  const missing = names.filter((n) => !q.get(n));
  if (missing.length) {
    say(`Not launched by a cmi5 LMS (the link has no ${missing.join(', ')}): the lesson runs, and nothing is recorded.`);
    return null;
  }
  let actor;
  try {
    actor = JSON.parse(q.get('actor'));
  } catch {
    say('The launch link\'s actor is not JSON: the lesson runs, and nothing is recorded.');
    return null;
  }
  const endpoint = q.get('endpoint').replace(/\/?$/, '/');
  return { endpoint, fetch: q.get('fetch'), actor, registration: q.get('registration'), activityId: q.get('activityId') };
}

/** The record store's session for `launch`: its token and launch data, and calls
 *  that send statements (in order) and keep the state (the latest, in order). */
async function connect(launch) {
  const signal = AbortSignal.timeout(TIMEOUT_MS);
  const answer = await fetch(launch.fetch, { method: 'POST', signal });
  const body = await answer.json().catch(() => ({}));
  if (!answer.ok || !body['auth-token']) throw new Error(`the fetch URL gave no token (${answer.status}${body['error-text'] ? `: ${body['error-text']}` : ''})`);
  const headers = { Authorization: `Basic ${body['auth-token']}`, 'X-Experience-API-Version': XAPI_VERSION };
  const json = { ...headers, 'Content-Type': 'application/json' };
  const stateUrl = (stateId) => {
    const q = new URLSearchParams({ stateId, activityId: launch.activityId, agent: JSON.stringify(launch.actor), registration: launch.registration });
    return `${launch.endpoint}activities/state?${q}`;
  };
  const got = await fetch(stateUrl('LMS.LaunchData'), { headers, signal });
  if (!got.ok) throw new Error(`the record store gave no launch data (${got.status})`);
  const launchData = await got.json();
  const keptAnswer = await fetch(stateUrl(STATE_ID), { headers, signal });
  const kept = keptAnswer.ok ? await keptAnswer.json().catch(() => null) : null;
  let statements = Promise.resolve();
  let states = Promise.resolve();
  let latest = null;
  /** The statement of `verb` with `result` (and the moveOn category when `moveOn`). */
  const statement = (verb, result, moveOn) => {
    const template = launchData.contextTemplate ?? {};
    const context = {
      ...template,
      registration: launch.registration,
      contextActivities: {
        ...template.contextActivities,
        category: [...(template.contextActivities?.category ?? []), { id: CMI5 }, ...(moveOn ? [{ id: MOVE_ON }] : [])],
      },
    };
    if (verb === 'passed' && launchData.masteryScore !== undefined) context.extensions = { ...context.extensions, [MASTERY]: launchData.masteryScore };
    return {
      actor: launch.actor,
      verb: VERBS[verb],
      object: { id: launch.activityId, objectType: 'Activity' },
      context,
      timestamp: new Date().toISOString(),
      ...(result ? { result } : {}),
    };
  };
  const post = (verb, body) => fetch(`${launch.endpoint}statements`, { method: 'POST', keepalive: true, headers: json, body })
    .then((r) => {
      if (!r.ok) throw new Error(`${r.status}`);
    })
    .catch((err) => say(`The record store did not take the ${verb} statement (${err.message ?? err}): this session's record may be incomplete.`));
  return {
    launchData,
    /** The state document kept for this registration: { saved, completed }, or null. */
    kept: kept && typeof kept === 'object' ? kept : null,
    /** Sends `verb`'s statement after those before it. */
    send(verb, { result, moveOn = false } = {}) {
      const body = JSON.stringify(statement(verb, result, moveOn));
      statements = statements.then(() => post(verb, body));
    },
    /** Sends `verb`'s statement now, not waiting for those before it: as the page
     *  is left, when a chained call might never run. */
    sendNow(verb, { result } = {}) {
      post(verb, JSON.stringify(statement(verb, result, false)));
    },
    /** Keeps `document` as the state: the latest one given, PUT after the one before. */
    keep(document) {
      const first = latest === null;
      latest = JSON.stringify(document);
      if (!first) return;
      states = states.then(() => {
        const body = latest;
        latest = null;
        return fetch(stateUrl(STATE_ID), { method: 'PUT', keepalive: true, headers: json, body })
          .then((r) => {
            if (!r.ok) throw new Error(`${r.status}`);
          })
          .catch((err) => say(`The record store did not keep the state (${err.message ?? err}): a later launch may resume from an earlier one.`));
      });
    },
  };
}

const began = Date.now();
const launch = launchParameters();
// The session starts, and the kept state is read, before the lesson is framed: so
// nothing the lesson reports can overwrite the kept state before it is restored.
let session = null;
if (launch) {
  try {
    session = await connect(launch);
    const resuming = Boolean(session.kept?.saved);
    say(`Your course records this lesson (cmi5)${resuming ? ': resuming where you left it' : ''}.`);
    session.send('initialized');
  } catch (err) {
    session = null;
    say(`cmi5: the session could not start (${err.message ?? err}); the lesson runs, and nothing is recorded.`);
  }
}
const normal = session?.launchData.launchMode === 'Normal';
let completed = Boolean(session?.kept?.completed);
let terminated = false;

const lesson = frameLesson({
  ready() {
    if (session?.kept?.saved) lesson.restore(session.kept.saved);
  },
  score(event) {
    if (!session || terminated) return;
    say(`Your course records this lesson (cmi5): score ${event.score} of ${event.max}${completed || event.completed ? ', lesson complete' : ''}.`);
    // Browse and Review launches record nothing towards completion, and a
    // registration is completed and passed once.
    if (!event.completed || completed || !normal) return;
    completed = true;
    const time = duration(Date.now() - began);
    session.send('completed', { result: { completion: true, duration: time }, moveOn: true });
    // The lesson passes only complete (scaled 1), which meets any mastery score.
    const score = event.max > 0 ? { score: { scaled: scaled(event), raw: event.score, min: 0, max: event.max } } : {};
    session.send('passed', { result: { success: true, ...score, duration: time }, moveOn: true });
  },
  saved(state) {
    // Browse and Review launches leave the Normal launches' state as it was.
    if (session && normal && !terminated) session.keep({ saved: state, completed });
  },
  refused(message) {
    say(`The kept state could not be restored, so the lesson starts from the beginning (${message}).`);
  },
});

// Leaving: the terminated statement, sent at once so that it outlives the page.
window.addEventListener('pagehide', () => {
  if (!session || terminated) return;
  terminated = true;
  session.sendNow('terminated', { result: { duration: duration(Date.now() - began) } });
});
