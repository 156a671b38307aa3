// The rate study: each enabled scheme run as a sampled-data controller over the
// 1-2-5 series of rates from 100 Hz to 20 kHz (the digital group's other fields
// kept) beside its continuous-time run, in the worker pool; the chart, summary and
// CSV are the module's, as `els rates` writes them. A change on the page cancels it.
import { rateReport } from '../pkg/els_playground.js';
import { $ } from './dom.js';
import { DARK, download } from './plots.js';

const FROM_HZ = 100;
const TO_HZ = 20_000;

/** Methods of the page's App. */
export const rates = {
  buildRateStudy() {
    $('rate-study').addEventListener('click', () => this.rateStudy());
  },

  async rateStudy() {
    const scenario = this.scenarioUsed;
    const schemes = this.enabledWithResults().map((s) => s.name);
    if (!scenario || document.body.dataset.state !== 'done' || !schemes.length) {
      $('rate-state').textContent = 'Wait for the runs to finish (and enable a scheme) first.';
      return;
    }
    const state = $('rate-state');
    $('rate-result').replaceChildren();
    this.rateRun = null;
    $('rate-section').dataset.state = 'running';
    state.textContent = `Running ${schemes.join(', ')} at every rate from ${FROM_HZ} Hz to ${TO_HZ / 1000} kHz…`;
    const lines = new Map();
    const failures = [];
    const outcome = await this.runner.run(scenario, schemes, {
      onProgress: () => {},
      onResult: (scheme, data) => {
        if (data.type === 'failed') failures.push(`${scheme}: ${data.message}`);
        else lines.set(scheme, data.lines);
        state.textContent = `${lines.size + failures.length} of ${schemes.length} scheme(s) done…`;
      },
    }, { type: 'rates', from: FROM_HZ, to: TO_HZ });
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
    this.rateRun = { lines: all, failures, effort: this.plant.dofs[0].effort };
    this.showRateReport();
    state.textContent = `Done: ${all.length} runs.`;
    $('rate-section').dataset.state = 'done';
  },

  /** Draws the last rate study's chart, summary and downloads in the page's colour
   *  scheme; again when the scheme changes. */
  showRateReport() {
    if (!this.rateRun) return;
    const { lines, failures, effort } = this.rateRun;
    const report = rateReport(lines, effort, DARK.matches ? 'dark' : 'light');
    const blob = new Blob([report.svg], { type: 'image/svg+xml' });
    if (this.rateUrl) URL.revokeObjectURL(this.rateUrl);
    this.rateUrl = URL.createObjectURL(blob);
    const img = document.createElement('img');
    img.alt = 'IAE of e1,1 and chattering of the first torque against the sampling rate, per scheme, with the continuous-time values dashed';
    img.src = this.rateUrl;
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
  },
};
