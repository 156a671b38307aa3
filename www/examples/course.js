// An example course page: it drives the embedded playground through its postMessage
// API (docs/embedding.md) and writes each run's numbers into its own table.
const frame = document.getElementById('playground');
const state = document.getElementById('exercise-state');
const rows = document.getElementById('results');
const origin = new URL(frame.src, location.href).origin;
let asked = null;

function send(message) {
  frame.contentWindow.postMessage(message, origin);
}

window.addEventListener('message', (e) => {
  if (e.source !== frame.contentWindow || e.origin !== origin) return;
  const data = e.data;
  if (data?.type === 'els-playground:height') frame.height = String(data.height);
  else if (data?.type === 'els-playground:ready') state.textContent = 'Loading the first run…';
  else if (data?.type === 'els-playground:run-started') state.textContent = 'Running…';
  else if (data?.type === 'els-playground:error') state.textContent = `The playground says: ${data.message}`;
  else if (data?.type === 'els-playground:run-finished' && asked === null) {
    // The playground's own first run: the exercise can start.
    state.textContent = 'Ready: choose a value of k.';
    for (const b of buttons) b.disabled = false;
  } else if (data?.type === 'els-playground:run-finished') {
    const m = data.metrics.direct;
    if (!m) return;
    const tr = document.createElement('tr');
    for (const text of [asked, data.statuses.direct, m.iae[0].toFixed(4), m.iae[1].toFixed(4), m.miac[0].toFixed(3)]) {
      const td = document.createElement('td');
      td.textContent = String(text);
      tr.append(td);
    }
    rows.append(tr);
    state.textContent = `Done for k = ${asked}.`;
    asked = null;
  }
});

const buttons = [...document.querySelectorAll('button[data-k]')];
for (const button of buttons) {
  button.addEventListener('click', () => {
    asked = Number(button.dataset.k);
    send({ type: 'els-playground:set', fields: { 'direct.k': asked } });
  });
}
