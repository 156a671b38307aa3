// The rate study: each enabled scheme run as a sampled-data controller over the
// 1-2-5 series of rates of the module's page range (`forms().rates`; the digital
// group's other fields kept) beside its continuous-time run, in a worker pool of
// its own on the explorer's module; the chart, summary and CSV are that module's,
// as `els rates` writes them. A change on the page cancels it (`cancel`).
import { forms } from '../pkg/els_playground.js';
import { rateReport } from '../pkg/els_explorer.js';
import { $ } from './dom.js';
import { DARK, download } from './plots.js';

export class RateStudy {
  /** Runs the scenario and schemes of `session` in `pool` (a PanelPool). */
  constructor(session, pool) {
    this.session = session;
    this.pool = pool;
    this.range = forms().rates;
  }

  /** Stops the study in flight, if any: the page changed. */
  cancel() {
    this.pool.cancel();
  }

  build() {
    $('rate-range').textContent = this.range.label;
    $('rate-study').addEventListener('click', () => this.run());
  }

  async run() {
    const { session } = this;
    const scenario = session.scenarioUsed;
    const schemes = session.enabledWithResults().map((s) => s.name);
    if (!scenario || !session.done || !schemes.length) {
      $('rate-state').textContent = 'Wait for the runs to finish (and enable a scheme) first.';
      return;
    }
    const state = $('rate-state');
    $('rate-result').replaceChildren();
    this.last = null;
    $('rate-section').dataset.state = 'running';
    state.textContent = `Running ${schemes.join(', ')} at every rate from ${this.range.label}…`;
    const lines = new Map();
    const failures = [];
    const outcome = await this.pool.runner().run(scenario, schemes, {
      onProgress: () => {},
      onResult: (scheme, data) => {
        if (data.type === 'failed') failures.push(`${scheme}: ${data.message}`);
        else lines.set(scheme, data.lines);
        state.textContent = `${lines.size + failures.length} of ${schemes.length} scheme(s) done…`;
      },
    }, { type: 'rates', from: this.range.from, to: this.range.to });
    if (outcome.cancelled) {
      state.textContent = 'The rate study was cancelled by a change; run it again.';
      $('rate-section').dataset.state = 'cancelled';
      return;
    }
    const all = schemes.filter((s) => lines.has(s)).flatMap((s) => lines.get(s));
    if (!all.length) {
      state.textContent = `The rate study failed: ${failures.join('; ')}`;
      $('rate-section').dataset.state = 'failed';
      return;
    }
    this.last = { lines: all, failures, effort: session.model.plant.dofs[0].effort };
    this.showReport();
    state.textContent = `Done: ${all.length} runs.`;
    $('rate-section').dataset.state = 'done';
  }

  /** Draws the last rate study's chart, summary and downloads in the page's colour
   *  scheme; again when the scheme changes. */
  showReport() {
    if (!this.last) return;
    const { lines, failures, effort } = this.last;
    const report = rateReport(lines, effort, DARK.matches ? 'dark' : 'light');
    const blob = new Blob([report.svg], { type: 'image/svg+xml' });
    if (this.chartUrl) URL.revokeObjectURL(this.chartUrl);
    this.chartUrl = URL.createObjectURL(blob);
    const img = document.createElement('img');
    img.alt = 'IAE of e1,1 and chattering of the first torque against the sampling rate, per scheme, with the continuous-time values dashed';
    img.src = this.chartUrl;
    img.className = 'rate-chart';
    const summary = document.createElement('pre');
    summary.className = 'rate-summary';
    summary.textContent = report.summary + failures.map((f) => `failed: ${f}\n`).join('');
    const csv = document.createElement('button');
    csv.type = 'button';
    csv.textContent = 'rates.csv';
    csv.addEventListener('click', () => download(new Blob([report.csv], { type: 'text/csv' }), 'rates.csv'));
    const svg = document.createElement('button');
    svg.type = 'button';
    svg.textContent = 'rates.svg';
    svg.addEventListener('click', () => download(blob, 'rates.svg'));
    $('rate-result').replaceChildren(img, summary, csv, ' ', svg);
  }
}
