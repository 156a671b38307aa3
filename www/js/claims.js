// The claims panel: the checks of the paper's claims C1-C8 as `els claims` runs
// them (the explorer's `ClaimPlan`: the same plan, runs and predicates), each run
// in the explorer's worker pool, then each claim with its words, each check's
// verdict and evidence, and a link per run that loads it into the main view. The
// verdicts are the module's claims.json, byte for byte the CLI's for the same seed
// count, and the panel offers it for download.
import { ClaimPlan, claimSeeds } from '../pkg/els_explorer.js';
import { $ } from './dom.js';
import { download } from './plots.js';
import { fieldText } from './controls.js';
import { getPath, writePin } from './state.js';
import { readNumber, button } from './explorer.js';

export class ClaimsPanel {
  /** Runs the claims' checks in `pool` (a PanelPool); a run's link opens it in the
   *  main view of `model` (the page follows its URL). */
  constructor(model, pool) {
    this.model = model;
    this.pool = pool;
    this.field = claimSeeds();
  }

  build() {
    $('claims-seeds').value = String(this.field.default);
    $('claims-seeds-hint').textContent = `(${this.field.min} to ${this.field.max}; the study takes ${this.field.default}, and 1 or 2 is quicker)`;
    $('claims-run').addEventListener('click', () => this.run());
    $('claims-stop').addEventListener('click', () => this.pool.cancel());
    $('claims-seeds').addEventListener('input', () => {
      $('claims-error').textContent = '';
    });
  }

  /** The seed count in the form: { value } or { error } naming the field and its range. */
  readSeeds() {
    return readNumber($('claims-seeds').value, this.field.label, this.field);
  }

  /** Runs every planned run, then shows the verdicts; a new click starts again. */
  async run() {
    const say = (text) => { $('claims-state').textContent = text; };
    const seeds = this.readSeeds();
    if (seeds.error) {
      $('claims-error').textContent = seeds.error;
      return;
    }
    let plan;
    try {
      plan = new ClaimPlan(seeds.value);
    } catch (err) {
      $('claims-error').textContent = err.message ?? String(err);
      return;
    }
    const runs = plan.runs();
    const job = { runs, ran: new Array(runs.length), failures: [], finished: 0, started: performance.now() };
    this.job = job;
    $('claims-result').replaceChildren();
    $('claims-error').textContent = '';
    $('claims-section').dataset.state = 'running';
    $('claims-stop').disabled = false;
    const bar = $('claims-progress');
    bar.hidden = false;
    bar.value = 0;
    say(`Running the ${runs.length} runs of the claims' checks (${seedWords(seeds.value)})…`);
    const tasks = runs.map((r, i) => ({ scheme: r.scheme, i }));
    const outcome = await this.pool.runner().run(null, tasks, {
      onProgress: () => {},
      onResult: (scheme, data) => {
        if (this.job !== job) return;
        job.finished += 1;
        bar.value = job.finished / runs.length;
        if (data.type === 'failed') job.failures.push(`${runs[data.i] ? describe(runs[data.i]) : 'the workers'}: ${data.message}`);
        else job.ran[data.i] = data.ran;
        say(`Ran ${job.finished} of ${runs.length} runs (${seconds(job)} s)…`);
      },
    }, { type: 'claim-run', seeds: seeds.value });
    if (this.job !== job) {
      plan.free();
      return;
    }
    $('claims-stop').disabled = true;
    bar.hidden = true;
    try {
      if (outcome.cancelled) {
        $('claims-section').dataset.state = 'stopped';
        say(`Stopped after ${job.finished} of ${runs.length} runs (${seconds(job)} s): a verdict needs all its runs, so none is shown. Click "Check the claims" to start again.`);
        return;
      }
      if (job.failures.length) throw new Error(`${job.failures.length} run(s) failed, so no verdict is shown: ${job.failures.slice(0, 3).join('; ')}`);
      const { json, evidence } = plan.judge(job.ran.map((r) => r.outcome));
      job.ms = performance.now() - job.started;
      const doc = JSON.parse(json);
      this.show(doc, job, json, evidence);
      $('claims-section').dataset.state = 'done';
      const checks = doc.claims.flatMap((c) => c.checks);
      const counts = new Map();
      for (const c of checks) counts.set(c.reading_words, (counts.get(c.reading_words) ?? 0) + 1);
      const fewer = seeds.value < this.field.default
        ? ` With fewer seeds than the study's ${this.field.default}, a check may read otherwise than in the study's table (docs/reproduction.md, section 10).` : '';
      say(`Done: ${runs.length} runs in ${seconds(job)} s; ${checks.length} checks: ${[...counts].map(([w, n]) => `${n} ${w}`).join(', ')}.${fewer}`);
      window.__elsClaims = { seeds: seeds.value, runs: runs.length, ms: job.ms };
    } catch (err) {
      $('claims-section').dataset.state = 'failed';
      say('');
      $('claims-error').textContent = err.message ?? String(err);
    } finally {
      plan.free();
    }
  }

  /** Shows every claim of `doc` (claims.json, with each check's `evidence` in a
   *  line) and the download of its `text`. */
  show(doc, job, text, evidence) {
    const out = $('claims-result');
    const files = document.createElement('p');
    files.className = 'exports';
    files.append(button('claims.json', () => download(new Blob([text], { type: 'application/json' }), 'claims.json'),
      `Every claim, check, verdict, evidence and run, as ${doc.command} writes it`));
    const list = document.createElement('ol');
    list.className = 'claims-list';
    const index = new Map(job.runs.map((r, i) => [runKey(r), i]));
    for (const claim of doc.claims) {
      const item = document.createElement('li');
      item.className = 'claim';
      item.dataset.claim = claim.id;
      const title = document.createElement('h3');
      title.textContent = `${claim.id}: ${claim.short}`;
      const words = document.createElement('blockquote');
      words.textContent = `“${claim.statement}” (the paper, Section IV)`;
      const checks = document.createElement('ul');
      checks.className = 'claim-checks';
      for (const check of claim.checks) checks.append(this.checkElement(check, evidence.shift(), job, index));
      item.append(title, words, paragraph(`The rule: ${claim.checks[0].rule}.`, 'note-line'), checks);
      list.append(item);
    }
    out.replaceChildren(files, list);
  }

  /** One check: its verdict in words, its runs in a line, its `evidence`, its
   *  note, and its runs as links. */
  checkElement(check, evidence, job, index) {
    const li = document.createElement('li');
    li.dataset.check = check.check;
    li.dataset.reading = check.reading;
    const head = document.createElement('p');
    const verdict = document.createElement('strong');
    verdict.className = `verdict verdict-${check.reading}`;
    verdict.textContent = check.reading_words;
    head.append(`${check.check}: `, verdict);
    const setup = `${check.preset}: ${check.schemes.join(', ')}; ${seedWords(check.seeds)}; ${check.t_f} s, ${check.integrator} at dt = ${check.dt} s.`;
    const runs = document.createElement('details');
    const summary = document.createElement('summary');
    summary.textContent = `Its ${check.runs.length} runs: open one in the view above`;
    const links = document.createElement('ul');
    links.className = 'claim-runs';
    for (const r of check.runs) {
      const i = index.get(runKey(r));
      const a = document.createElement('a');
      const link = this.link(job.runs[i]);
      a.href = link.hash;
      a.title = link.title;
      a.textContent = describe(r);
      a.addEventListener('click', () => $('plots').scrollIntoView({ block: 'start' }));
      const run = document.createElement('li');
      run.append(a, `: ${job.ran[i].plain}`);
      links.append(run);
    }
    runs.append(summary, links);
    li.append(head, paragraph(`Runs: ${setup}`), paragraph(`Evidence: ${evidence}.`), paragraph(check.note, 'note-line'), runs);
    return li;
  }

  /** The permalink of planned run `run` and what it opens in words: { hash,
   *  title }. It shows the run's scheme alone, on the page's preset whose fields
   *  differ least from the run's scenario, with those fields changed (its noise
   *  seed and horizon among them when they differ). */
  link(run) {
    let best = null;
    for (const preset of this.model.presets) {
      const { fields } = this.model.catalog.get(preset.plant);
      if (fields.some((f) => getPath(run.scenario, f.path) === undefined)) continue;
      const overrides = {};
      for (const f of fields) {
        const text = fieldText(f, getPath(run.scenario, f.path));
        if (text !== fieldText(f, getPath(preset.scenario, f.path))) overrides[f.path] = text;
      }
      const size = Object.keys(overrides).length - (preset.name === run.preset ? 0.5 : 0);
      if (!best || size < best.size) best = { size, preset: preset.name, overrides, fields };
    }
    const changed = Object.keys(best.overrides).map((path) => best.fields.find((f) => f.path === path).label);
    return {
      hash: `#${writePin({ preset: best.preset, schemes: [run.scheme], overrides: best.overrides })}`,
      title: `Opens the preset ${best.preset} with ${run.scheme} alone${changed.length ? `, changing ${changed.join('; ')}` : ''}`,
    };
  }
}

/** A run's key in the plan and in claims.json. */
const runKey = (r) => `${r.preset}/${r.scheme}/${r.seed}/${r.t_f}`;

/** "noise seed 1", or "noise seeds 1 to 20". */
const seedWords = (n) => (n === 1 ? 'noise seed 1' : `noise seeds 1 to ${n}`);

/** "kappa-c, direct, seed 3, 400 s". */
const describe = (r) => `${r.preset}, ${r.scheme}, seed ${r.seed}, ${r.t_f} s`;

/** The seconds since `job` started, to a tenth. */
const seconds = (job) => ((performance.now() - job.started) / 1000).toFixed(1);

function paragraph(text, className) {
  const p = document.createElement('p');
  p.textContent = text;
  if (className) p.className = className;
  return p;
}
