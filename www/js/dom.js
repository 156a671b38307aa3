// Small DOM helpers shared by the page's modules.

/** The element with id `id`. */
export const $ = (id) => document.getElementById(id);

/** Says `message` in the page's status line. */
export function note(message) {
  $('run-state').textContent = message;
}

/** Replaces the page's content with a message the user can read. */
export function fatal(message) {
  const box = $('fatal');
  box.hidden = false;
  box.textContent = message;
  $('run-state').textContent = 'The simulator is not available.';
  document.body.dataset.state = 'error';
}

/** Resolves in a new task, so that the page may handle input and paint before the
 *  work that follows (scheduler.yield where there is one; a message elsewhere,
 *  which, unlike a timeout, is not held back by nesting). */
export function nextTask() {
  if (globalThis.scheduler?.yield) return scheduler.yield();
  return new Promise((resolve) => {
    const channel = new MessageChannel();
    channel.port1.onmessage = () => resolve();
    channel.port2.postMessage(null);
  });
}
