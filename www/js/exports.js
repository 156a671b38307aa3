// Downloads of what the page shows: each trace as CSV (the bytes `els run` writes)
// and the scenario with its metrics, and every pin's, as JSON.
import { $ } from './dom.js';
import { download } from './plots.js';

/** Methods of the page's App. */
export const exports = {
  buildExports(shown) {
    const box = $('exports');
    box.replaceChildren();
    for (const s of shown) {
      const b = document.createElement('button');
      b.type = 'button';
      b.textContent = `${s.name}.csv`;
      b.dataset.export = `csv-${s.name}`;
      b.setAttribute('aria-label', `${s.name}.csv: download the ${s.label} trace`);
      b.addEventListener('click', () => download(new Blob([this.charts.csv(s.name)], { type: 'text/csv' }), `${s.name}.csv`));
      box.append(b);
    }
    const j = document.createElement('button');
    j.type = 'button';
    j.textContent = 'scenario + metrics.json';
    j.dataset.export = 'json';
    j.addEventListener('click', () => {
      const metricsOf = (results) => Object.fromEntries([...results].map(([name, run]) => [name, run.metrics]));
      const metrics = metricsOf(shown.map((s) => [s.name, this.results.get(s.name)]));
      const pins = this.state.pins.filter((p) => p.results).map((p) => ({
        label: this.pinLabel(p),
        preset: p.preset,
        changed: p.overrides,
        scenario: p.scenario,
        metrics: metricsOf(p.results),
      }));
      const body = JSON.stringify({ scenario: this.scenarioUsed, metrics, pins }, null, 2);
      download(new Blob([body], { type: 'application/json' }), 'els-run.json');
    });
    box.append(j);
  }
};
