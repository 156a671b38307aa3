// Downloads of what the page shows: each trace as CSV (the bytes `els run` writes)
// and the scenario with its metrics, and every pin's, as JSON (each `metrics` the
// bytes of `els run`'s metrics.json, indented to where it stands).
import { metricsJson } from '../pkg/els_playground.js';
import { $ } from './dom.js';
import { download } from './plots.js';

/** JSON text the module wrote, to be placed as it is in a larger document. */
class JsonText {
  constructor(text) {
    this.text = text;
  }
}

/** `value` as JSON.stringify(value, null, 2) writes it, nested `pad` deep, with each
 *  JsonText in it written as its own text. */
function layout(value, pad = '') {
  if (value instanceof JsonText) return value.text.replaceAll('\n', `\n${pad}`);
  const inner = `${pad}  `;
  if (Array.isArray(value)) {
    return value.length ? `[\n${value.map((v) => inner + layout(v, inner)).join(',\n')}\n${pad}]` : '[]';
  }
  if (value !== null && typeof value === 'object') {
    const keys = Object.keys(value).filter((k) => value[k] !== undefined);
    return keys.length ? `{\n${keys.map((k) => `${inner}${JSON.stringify(k)}: ${layout(value[k], inner)}`).join(',\n')}\n${pad}}` : '{}';
  }
  return JSON.stringify(value);
}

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
    const metricsOf = (results) => new JsonText(metricsJson(Object.fromEntries([...results].map(([name, run]) => [name, run.metrics]))));
    const metrics = metricsOf(shown.map((s) => [s.name, session.results.get(s.name)]));
    const pinned = pins.all().filter((p) => p.results).map((p) => ({
      label: pins.label(p),
      preset: p.preset,
      changed: p.overrides,
      scenario: p.scenario,
      metrics: metricsOf(p.results),
    }));
    const body = layout({ scenario: session.scenarioUsed, metrics, pins: pinned });
    download(new Blob([body], { type: 'application/json' }), 'els-run.json');
  });
  box.append(j);
}
