// What the SCORM and cmi5 launchers of a course package share: the playground framed
// in lesson mode (`../index.html?embed=1&lesson=NAME`, its events accepted from that
// frame only), its height followed, the status line, and the saved state asked for
// whenever the lesson or the runs change, so that the launcher can keep it.
// scripts/course-packages.mjs writes the launcher pages; docs/embedding.md, "Course
// packages", says what each kind reports.

const PREFIX = 'els-playground:';
/** The events after which the student's state is kept again. */
const KEEP_AFTER = ['lesson-step', 'lesson-answer', 'lesson-check', 'run-finished', 'state-restored'];

/** Says `text` in the launcher's status line. */
export function say(text) {
  document.getElementById('course-status').textContent = text;
}

/** A lesson's score as a fraction in [0, 1] (a lesson with nothing to score is whole once completed). */
export const scaled = ({ score, max, completed }) => (max > 0 ? score / max : Number(completed));

/**
 * Frames the lesson the page names (`data-lesson`) and calls `on` with what the
 * launcher reports: `ready()` once the playground is up (the moment to restore a
 * state: `restore(saved)` sends it), `score({ score, max, completed })` on every
 * score, `saved(state)` with the saved state after each change of the lesson or
 * the runs, and `refused(message)` when a restored state was refused. Returns
 * { restore }.
 */
export function frameLesson(on) {
  const lesson = document.documentElement.dataset.lesson;
  const frame = document.getElementById('playground');
  const origin = location.origin;
  const link = new URL('../index.html', location.href);
  link.search = new URLSearchParams({ embed: '1', lesson, ...(origin !== 'null' ? { origin } : {}) }).toString();
  const post = (message) => frame.contentWindow.postMessage(message, origin === 'null' ? '*' : origin);
  let asked = false;
  let again = false;
  // While a restored state is on its way, the scores the lesson posts are held, and
  // the last of them (the restored lesson's) is reported once the state is in:
  // the LMS never sees the fresh page's score in between.
  let restoring = false;
  let held = null;
  // One get-state at a time: a change while one is out asks once more after it.
  const keep = () => {
    if (asked) {
      again = true;
      return;
    }
    asked = true;
    post({ type: `${PREFIX}get-state`, id: 'keep' });
  };
  window.addEventListener('message', (e) => {
    if (e.source !== frame.contentWindow || typeof e.data?.type !== 'string' || !e.data.type.startsWith(PREFIX)) return;
    const kind = e.data.type.slice(PREFIX.length);
    // A restore ends with its answer, or with any error (a request the page could
    // not handle has no id); an error may also be a get-state's.
    if (restoring && (kind === 'state-restored' || kind === 'error')) {
      restoring = false;
      if (held) on.score(held);
      held = null;
    }
    if (kind === 'error') asked = false;
    if (kind === 'height') frame.style.height = `${e.data.height}px`;
    else if (kind === 'ready') on.ready();
    else if (kind === 'lesson-score' && restoring) held = e.data;
    else if (kind === 'lesson-score') {
      on.score(e.data);
      keep();
    } else if (kind === 'state' && e.data.id === 'keep') {
      asked = false;
      on.saved(e.data.saved);
      if (again) {
        again = false;
        keep();
      }
    } else if (kind === 'error' && e.data.id === 'resume') on.refused(e.data.message);
    if (KEEP_AFTER.includes(kind)) keep();
  });
  frame.src = link.href;
  return {
    restore(saved) {
      restoring = true;
      post({ type: `${PREFIX}set-state`, state: saved, id: 'resume' });
    },
  };
}
