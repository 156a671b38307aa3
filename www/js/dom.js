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
