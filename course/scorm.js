// The SCORM launcher (SCORM 1.2 or 2004, as the page's data-scorm says): finds the
// LMS's API (`API` or `API_1484_11`) in a parent frame or the window that opened
// this one, frames the lesson (launcher.js) and reports to the LMS: the status
// (1.2 cmi.core.lesson_status, 2004 cmi.completion_status and cmi.success_status),
// the score of the lesson's questions and checks (raw 0-100; 2004 also scaled), the
// step as the location, and the whole saved state as cmi.suspend_data, from which a
// later session resumes. Without an LMS the lesson runs and nothing is recorded.
import { frameLesson, say, scaled } from './launcher.js';

const VERSION = document.documentElement.dataset.scorm;
/** Each version's API object, calls and data model elements; `limit` is the
 *  length cmi.suspend_data may have. */
const RUNTIMES = {
  '1.2': {
    api: 'API', init: 'LMSInitialize', get: 'LMSGetValue', set: 'LMSSetValue', commit: 'LMSCommit', finish: 'LMSFinish',
    entry: 'cmi.core.entry', location: 'cmi.core.lesson_location', exit: 'cmi.core.exit', time: 'cmi.core.session_time',
    score: 'cmi.core.score', limit: 4096,
  },
  2004: {
    api: 'API_1484_11', init: 'Initialize', get: 'GetValue', set: 'SetValue', commit: 'Commit', finish: 'Terminate',
    entry: 'cmi.entry', location: 'cmi.location', exit: 'cmi.exit', time: 'cmi.session_time',
    score: 'cmi.score', limit: 64000,
  },
};
const rt = RUNTIMES[VERSION];

/** The LMS's API object: searched up the frames above this one, then up those above
 *  the window that opened the top one (a window of another origin is passed over). */
function findApi() {
  const upFrom = (start) => {
    for (let win = start, hops = 0; win && hops < 10; win = win.parent, hops += 1) {
      try {
        if (win[rt.api]) return win[rt.api];
      } catch { /* another origin */ }
      if (win.parent === win) break;
    }
    return null;
  };
  const opener = window.top.opener;
  return upFrom(window) ?? (opener ? upFrom(opener) : null);
}

/** Session time in the version's format: 1.2 HHHH:MM:SS.SS, 2004 ISO 8601 (PT…S). */
function sessionTime(ms) {
  const cs = Math.round(ms / 10);
  const h = Math.floor(cs / 360000);
  const m = Math.floor(cs / 6000) % 60;
  const sec = ((cs % 6000) / 100).toFixed(2);
  if (VERSION === '1.2') return `${String(h).padStart(4, '0')}:${String(m).padStart(2, '0')}:${sec.padStart(5, '0')}`;
  return `PT${h}H${m}M${sec}S`;
}

/** The saved state as suspend data: its JSON, without the pins, then without the
 *  ensemble and the map, when it would be longer than the version allows. */
function suspendData(saved) {
  const tries = [saved, { ...saved, pins: [] }, { ...saved, pins: [], ensemble: null, map: null }];
  return tries.map((s) => JSON.stringify(s)).find((text) => text.length <= rt.limit) ?? null;
}

const api = findApi();
const began = Date.now();
const call = (name, ...args) => String(api[rt[name]](...args));
let resumeFrom = null;
let completed = false;
let live = false;

if (api) {
  if (call('init', '') !== 'true') say(`The LMS refused to start the session (${rt.init}); the lesson runs without recording.`);
  else {
    live = true;
    const suspended = call('get', 'cmi.suspend_data');
    if (suspended && call('get', rt.entry) !== 'ab-initio') {
      try {
        resumeFrom = JSON.parse(suspended);
      } catch {
        say('The LMS kept a state this lesson cannot read: it starts from the beginning.');
      }
    }
    const status = VERSION === '1.2' ? call('get', 'cmi.core.lesson_status') : call('get', 'cmi.completion_status');
    completed = ['completed', 'passed'].includes(status);
    if (!completed) call('set', VERSION === '1.2' ? 'cmi.core.lesson_status' : 'cmi.completion_status', 'incomplete');
    // Suspended from the start: a session whose leaving is not seen still resumes.
    call('set', rt.exit, 'suspend');
    call('commit', '');
  }
} else {
  say(`No LMS found (SCORM ${VERSION}): the lesson runs, and nothing is recorded.`);
}

const lesson = frameLesson({
  ready() {
    if (live && resumeFrom) lesson.restore(resumeFrom);
  },
  score(event) {
    if (!live) return;
    const raw = Math.round(100 * scaled(event));
    call('set', `${rt.score}.min`, '0');
    call('set', `${rt.score}.max`, '100');
    call('set', `${rt.score}.raw`, String(raw));
    if (VERSION === '2004') call('set', 'cmi.score.scaled', String(raw / 100));
    if (event.completed && !completed) {
      completed = true;
      if (VERSION === '1.2') call('set', 'cmi.core.lesson_status', 'completed');
      else {
        call('set', 'cmi.completion_status', 'completed');
        call('set', 'cmi.success_status', 'passed');
      }
    }
    call('commit', '');
    say(`Your course records this lesson (SCORM ${VERSION}): score ${event.score} of ${event.max}${completed ? ', lesson complete' : ''}.`);
  },
  saved(state) {
    if (!live) return;
    const text = suspendData(state);
    if (text === null) {
      say(`The state is too long for the LMS to keep (SCORM ${VERSION} keeps ${rt.limit} characters): a later session resumes from an earlier one.`);
      return;
    }
    call('set', 'cmi.suspend_data', text);
    call('set', rt.location, String(state.lesson?.step ?? 0));
    call('commit', '');
  },
  refused(message) {
    say(`The state the LMS kept could not be restored, so the lesson starts from the beginning (${message}).`);
  },
});

// Leaving: the state is kept for the next session ("suspend") and the session ends.
window.addEventListener('pagehide', () => {
  if (!live) return;
  call('set', rt.exit, 'suspend');
  call('set', rt.time, sessionTime(Date.now() - began));
  call('commit', '');
  call('finish', '');
  live = false;
});
