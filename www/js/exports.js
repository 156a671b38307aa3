// Downloads of what the page shows: each trace as CSV (the bytes `els run` writes)
// and the scenario with its metrics, and every pin's, as JSON.
import { $ } from './dom.js';
import { download } from './plots.js';

/** Puts a download button for each of the schemes `shown` and one for the JSON of
 *  the session's scenario and metrics with the pins'; each reads them when pressed. */
export function buildExports(shown, session, pins) {
  const box = $('exports');
  box.replaceChildren();
  for (const s of shown) {
    const b = document.createElement('button');
    b.type = 'button';
    b.textContent = `${s.name}.csv`;
    b.dataset.export = `csv-${s.name}`;
    b.setAttribute('aria-label', `${s.name}.csv: download the ${s.label} trace`);
    b.addEventListener('click', () => download(new Blob([session.charts.csv(s.name)], { type: 'text/csv' }), `${s.name}.csv`));
    box.append(b);
  }
  const j = document.createElement('button');
  j.type = 'button';
  j.textContent = 'scenario + metrics.json';
  j.dataset.export = 'json';
  j.addEventListener('click', () => {
    const metricsOf = (results) => Object.fromEntries([...results].map(([name, run]) => [name, run.metrics]));
    const metrics = metricsOf(shown.map((s) => [s.name, session.results.get(s.name)]));
    const pinned = pins.all().filter((p) => p.results).map((p) => ({
      label: pins.label(p),
      preset: p.preset,
      changed: p.overrides,
      scenario: p.scenario,
      metrics: metricsOf(p.results),
    }));
    const body = JSON.stringify({ scenario: session.scenarioUsed, metrics, pins: pinned }, null, 2);
    download(new Blob([body], { type: 'application/json' }), 'els-run.json');
  });
  box.append(j);
}
