// The cmi5 launcher (an assignable unit): reads the launch link's endpoint, fetch
// URL, actor, registration and activityId, takes the session's token from the fetch
// URL and the LMS's launch data from the record store, frames the lesson
// (launcher.js) and sends the cmi5 statements: initialized; completed and passed
// (with the score) once the lesson is complete, in the Normal launch mode; and
// terminated when the page is left. The student's whole saved state is kept in the
// record store's state resource (stateId below), from which a later launch of the
// same registration resumes. Without a launch link the lesson runs and nothing is
// recorded.
import { frameLesson, say, scaled } from './launcher.js';

const XAPI_VERSION = '1.0.3';
const STATE_ID = 'https://w3id.org/xapi/els-playground/state';
const CMI5 = 'https://w3id.org/xapi/cmi5/context/categories/cmi5';
const MOVE_ON = 'https://w3id.org/xapi/cmi5/context/categories/moveon';
const MASTERY = 'https://w3id.org/xapi/cmi5/context/extensions/masteryscore';
const VERBS = Object.fromEntries(['initialized', 'completed', 'passed', 'terminated']
  .map((v) => [v, { id: `http://adlnet.gov/expapi/verbs/${v}`, display: { 'en-US': v } }]));

/** An ISO 8601 duration of `ms` milliseconds, as xAPI results carry it. */
const duration = (ms) => `PT${(ms / 1000).toFixed(2)}S`;

/** The launch link's parameters, or null with the missing ones said. */
function launchParameters() {
  const q = new URLSearchParams(location.search);
  const names = ['endpoint', 'fetch', 'actor', 'registration', 'activityId'];
  const missing = names.filter((n) => !q.get(n));
  if (missing.length) {
    say(`Not launched by a cmi5 LMS (the link has no ${missing.join(', ')}): the lesson runs, and nothing is recorded.`);
    return null;
  }
  const endpoint = q.get('endpoint').replace(/\/?$/, '/');
  return { endpoint, fetch: q.get('fetch'), actor: JSON.parse(q.get('actor')), registration: q.get('registration'), activityId: q.get('activityId') };
}

/** The record store's session for `launch`: its token and launch data, and calls
 *  that send statements (one after another, in order) and keep the state. */
async function connect(launch) {
  const answer = await fetch(launch.fetch, { method: 'POST' });
  const body = await answer.json().catch(() => ({}));
  if (!answer.ok || !body['auth-token']) throw new Error(`the fetch URL gave no token (${answer.status}${body['error-text'] ? `: ${body['error-text']}` : ''})`);
  const headers = { Authorization: `Basic ${body['auth-token']}`, 'X-Experience-API-Version': XAPI_VERSION };
  const stateUrl = (stateId) => {
    const q = new URLSearchParams({ stateId, activityId: launch.activityId, agent: JSON.stringify(launch.actor), registration: launch.registration });
    return `${launch.endpoint}activities/state?${q}`;
  };
  const got = await fetch(stateUrl('LMS.LaunchData'), { headers });
  if (!got.ok) throw new Error(`the record store gave no launch data (${got.status})`);
  const launchData = await got.json();
  let queue = Promise.resolve();
  return {
    launchData,
    /** Sends the statement of `verb` with `result` (and the moveOn category when `moveOn`). */
    send(verb, { result, moveOn = false, keepalive = false } = {}) {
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
      const statement = {
        id: crypto.randomUUID(),
        actor: launch.actor,
        verb: VERBS[verb],
        object: { id: launch.activityId, objectType: 'Activity' },
        context,
        timestamp: new Date().toISOString(),
        ...(result ? { result } : {}),
      };
      queue = queue.then(() => fetch(`${launch.endpoint}statements`, {
        method: 'POST', keepalive, headers: { ...headers, 'Content-Type': 'application/json' }, body: JSON.stringify(statement),
      })).then((r) => {
        if (!r.ok) say(`The record store refused the ${verb} statement (${r.status}).`);
      }, (err) => say(`The ${verb} statement could not be sent (${err.message ?? err}).`));
      return queue;
    },
    /** The state kept for this registration, or null. */
    async kept() {
      const r = await fetch(stateUrl(STATE_ID), { headers });
      return r.ok ? r.json() : null;
    },
    keep(saved) {
      return fetch(stateUrl(STATE_ID), { method: 'PUT', headers: { ...headers, 'Content-Type': 'application/json' }, body: JSON.stringify(saved) });
    },
  };
}

const began = Date.now();
const launch = launchParameters();
// The session starts, and the kept state is read, before the lesson is framed: so
// nothing the lesson reports can overwrite the kept state before it is restored.
const session = launch
  ? await connect(launch).catch((err) => {
    say(`cmi5: the session could not start (${err.message ?? err}); the lesson runs, and nothing is recorded.`);
    return null;
  })
  : null;
let resumeFrom = null;
if (session) {
  await session.send('initialized');
  resumeFrom = await session.kept().catch(() => null);
  say(`cmi5: recording to ${new URL(launch.endpoint).host}${resumeFrom ? ', resuming from the kept state' : ''}.`);
}
let completed = false;
let terminated = false;

const lesson = frameLesson({
  ready() {
    if (resumeFrom) lesson.restore(resumeFrom);
  },
  score(event) {
    if (!session) return;
    say(`Your course records this lesson (cmi5): score ${event.score} of ${event.max}${completed || event.completed ? ', lesson complete' : ''}.`);
    // Browse and Review launches record nothing towards completion.
    if (!event.completed || completed || session.launchData.launchMode !== 'Normal') return;
    completed = true;
    const time = duration(Date.now() - began);
    session.send('completed', { result: { completion: true, duration: time }, moveOn: true });
    const mastery = session.launchData.masteryScore;
    if (mastery === undefined || scaled(event) >= mastery) {
      session.send('passed', { result: { success: true, score: { scaled: scaled(event), raw: event.score, min: 0, max: event.max }, duration: time }, moveOn: true });
    }
  },
  saved(state) {
    session?.keep(state).catch(() => say('The state could not be kept in the record store.'));
  },
  refused(message) {
    say(`The kept state could not be restored, so the lesson starts from the beginning (${message}).`);
  },
});

// Leaving: the terminated statement, sent so that it outlives the page.
window.addEventListener('pagehide', () => {
  if (!session || terminated) return;
  terminated = true;
  session.send('terminated', { result: { duration: duration(Date.now() - began) }, keepalive: true });
});
