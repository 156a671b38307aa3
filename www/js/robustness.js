// The robustness panel: an ensemble of the current scenario (noise seeds, and plant,
// actuator and noise parameters drawn around their values; the controllers never
// see the drawn values) run member by member in the explorer's worker pool. The
// members are handed to an `EnsembleRuns` of the explorer's module as the workers
// finish them, and it joins them in member order, so the bands (which the charts
// draw as it gives them), runs.csv and the table are those `els ensemble` writes
// for the same definition. The form's limits, groups and words are the module's
// (`forms().ensemble`). A change of the scenario drops the ensemble; Stop keeps
// what finished.
import { forms } from '../pkg/els_playground.js';
import { EnsembleRuns } from '../pkg/els_explorer.js';
import { $ } from './dom.js';
import { download } from './plots.js';
import { readNumber, writeDefinition, readDefinition, button } from './explorer.js';

/** Redraws of the charts and the table while an ensemble runs, at most every this many ms. */
const REDRAW_MS = 600;

export class EnsemblePanel {
  /** Runs ensembles of the scenario and schemes of `session` in `pool` (a
   *  PanelPool), keeps the definition in the state of `model`, and calls `redraw()`
   *  for the charts to show the bands. */
  constructor(model, session, pool, redraw) {
    this.model = model;
    this.session = session;
    this.pool = pool;
    this.redraw = redraw;
    this.form = forms().ensemble;
    this.fields = Object.fromEntries(this.form.fields.map((f) => [f.name, f]));
  }

  build() {
    const groups = $('ens-groups');
    for (const g of this.form.groups) {
      const row = document.createElement('div');
      row.className = 'ens-group';
      const label = document.createElement('label');
      label.htmlFor = `ens-${g.name}`;
      label.textContent = g.label;
      const level = document.createElement('input');
      Object.assign(level, { id: `ens-${g.name}`, type: 'text', inputMode: 'decimal', defaultValue: '0', size: 4 });
      const law = document.createElement('select');
      law.id = `ens-${g.name}-law`;
      law.setAttribute('aria-label', `${g.label}: distribution`);
      for (const l of this.form.laws) law.add(new Option(l.label, l.name));
      row.append(label, level, law);
      groups.append(row);
    }
    $('ens-run').addEventListener('click', () => this.run());
    $('ens-stop').addEventListener('click', () => this.stop());
    $('ens-clear').addEventListener('click', () => this.clear('Cleared.'));
    $('ens-form').addEventListener('input', () => {
      $('ens-error').textContent = '';
    });
    if (this.model.state.ensemble) this.fillForm(this.model.state.ensemble);
  }

  /** After the page took a saved state: drops the ensemble and fills the form with
   *  the state's definition, the form's defaults where it says nothing (the page
   *  runs it once the main runs are done). */
  restore() {
    this.clear();
    $('ens-error').textContent = '';
    for (const input of $('ens-form').querySelectorAll('input')) {
      if (input.type === 'checkbox') input.checked = input.defaultChecked;
      else input.value = input.defaultValue;
    }
    for (const select of $('ens-form').querySelectorAll('select')) select.selectedIndex = 0;
    if (this.model.state.ensemble) this.fillForm(this.model.state.ensemble);
  }

  /** Fills the form from a permalink's definition text. */
  fillForm(text) {
    for (const [key, value] of readDefinition(text)) {
      if (key === 'seeds') $('ens-seeds').value = value;
      else if (key === 'first') $('ens-first').value = value;
      else if (key === 'draw') $('ens-draw').value = value;
      else if (key === 'fixed') $('ens-fixed').checked = true;
      else if (this.form.groups.some((g) => g.name === key)) {
        const [law, level] = value.includes(':') ? value.split(':') : ['uniform', value];
        $(`ens-${key}`).value = level.replace('%', '');
        $(`ens-${key}-law`).value = law === 'normal' ? 'normal' : 'uniform';
      }
    }
  }

  /** The form as { definition, text } (text: its permalink form), or { error }. */
  readForm() {
    const { seeds: runs, first_seed: firstSeed, draw_seed: drawSeed } = this.fields;
    const seeds = readNumber($('ens-seeds').value, runs.label, runs);
    const first = readNumber($('ens-first').value, firstSeed.label, firstSeed);
    const draw = readNumber($('ens-draw').value, drawSeed.label, drawSeed);
    const failed = [seeds, first, draw].find((r) => r.error);
    if (failed) return { error: failed.error };
    const perturb = [];
    const parts = [['seeds', seeds.value], ['first', first.value], ['draw', draw.value]];
    for (const g of this.form.groups) {
      const level = readNumber($(`ens-${g.name}`).value, g.label, this.form.level);
      if (level.error) return { error: `${level.error} (0: not drawn)` };
      if (level.value === 0) continue;
      const law = $(`ens-${g.name}-law`).value;
      const spec = law === 'normal' ? `normal:${level.value}%` : `${level.value}%`;
      perturb.push(`${g.name}=${spec}`);
      parts.push([g.name, spec]);
    }
    const fixed = $('ens-fixed').checked;
    if (fixed) parts.push(['fixed', '1']);
    return {
      definition: { seeds: seeds.value, first_seed: first.value, fixed_seed: fixed, perturb, draw_seed: draw.value },
      text: writeDefinition(parts),
    };
  }

  async run() {
    const scenario = this.session.scenarioUsed;
    const schemes = this.session.enabledWithResults().map((s) => s.name);
    const say = (text) => { $('ens-state').textContent = text; };
    if (!scenario || !this.session.done || !schemes.length) {
      say('Wait for the runs above to finish (and enable a scheme) first.');
      return;
    }
    const form = this.readForm();
    let runs;
    try {
      if (form.error) throw new Error(form.error);
      runs = new EnsembleRuns(scenario, form.definition, schemes);
    } catch (err) {
      const label = this.fields[err.field]?.label ?? this.form.parts[err.field];
      $('ens-error').textContent = label ? `${label}: ${err.message.replace(/^\w+: /, '')}` : err.message;
      say('');
      return;
    }
    this.drop();
    this.showRuns(runs);
    const { description } = runs;
    this.model.state.ensemble = form.text;
    this.model.writeUrl();
    const n = form.definition.seeds;
    const ens = {
      key: JSON.stringify(scenario),
      schemes,
      description,
      finished: 0,
      total: n * schemes.length,
      failures: [],
      started: performance.now(),
    };
    this.ensemble = ens;
    // Every scheme's member k before any scheme's member k + 1: the bands of all
    // schemes grow together.
    const tasks = [];
    for (let k = 0; k < n; k++) for (const scheme of schemes) tasks.push({ scheme, k });
    $('ens-section').dataset.state = 'running';
    $('ens-stop').disabled = false;
    const bar = $('ens-progress');
    bar.hidden = false;
    bar.value = 0;
    say(`Running ${n} runs of ${schemes.join(', ')} (${description})…`);
    const outcome = await this.pool.runner().run(scenario, tasks, {
      onProgress: () => {},
      onResult: (scheme, data) => this.takeMember(ens, scheme, data),
    }, { type: 'member', definition: form.definition });
    if (this.ensemble !== ens) return;
    this.runs.flush();
    this.session.charts.bandsChanged();
    $('ens-stop').disabled = true;
    bar.hidden = true;
    const kept = ens.finished - ens.failures.length;
    const seconds = ((performance.now() - ens.started) / 1000).toFixed(1);
    ens.ms = performance.now() - ens.started;
    window.__elsEnsemble = { runs: kept, ms: ens.ms, schemes };
    if (outcome.cancelled) {
      say(`Stopped: ${kept} of ${ens.total} runs finished and kept (${seconds} s).`);
      $('ens-section').dataset.state = 'stopped';
    } else {
      say(`Done: ${kept} runs in ${seconds} s (${description}).`);
      $('ens-section').dataset.state = 'done';
    }
    this.show();
  }

  /** Takes one finished member: the ensemble joins it in its turn. */
  takeMember(ens, scheme, data) {
    if (this.ensemble !== ens) return;
    ens.finished += 1;
    $('ens-progress').value = ens.finished / ens.total;
    if (data.type === 'failed') ens.failures.push(`${scheme}, run ${data.k + 1}: ${data.message}`);
    this.runs.add(scheme, data.k, data.type === 'failed' ? null : data.run);
    this.session.charts.bandsChanged();
    // Drawing takes the main thread, which shares the cores with the workers: at
    // most a fifth of the time goes to it.
    const now = performance.now();
    if (now - (ens.drawn ?? 0) >= Math.max(REDRAW_MS, 4 * (ens.drawCost ?? 0))) {
      this.show();
      ens.drawn = performance.now();
      ens.drawCost = ens.drawn - now;
    }
  }

  stop() {
    if (this.ensemble && $('ens-section').dataset.state === 'running') this.pool.cancel();
  }

  /** Drops the ensemble, its bands and its table; `why` says so. */
  clear(why = '') {
    this.showRuns(null);
    this.drop(why);
  }

  /** Makes `runs` (an EnsembleRuns, or null) the ensemble whose bands the charts
   *  draw and whose table and files the panel shows. */
  showRuns(runs) {
    this.session.charts?.showBands(runs ? (name) => runs.bands(name) : undefined);
    this.runs?.free();
    this.runs = runs;
  }

  /** Stops and forgets the panel's run of an ensemble, leaving its bands and
   *  files as they are. */
  drop(why = '') {
    const running = $('ens-section').dataset.state === 'running';
    this.ensemble = null;
    if (running) this.pool.cancel();
    $('ens-result').replaceChildren();
    $('ens-progress').hidden = true;
    $('ens-stop').disabled = true;
    $('ens-section').dataset.state = why ? 'cleared' : 'idle';
    $('ens-state').textContent = why;
    if (why) this.redraw();
  }

  /** Called with each new scenario the main view runs: an ensemble of another one goes. */
  checkScenario(scenario) {
    if (this.ensemble && this.ensemble.key !== JSON.stringify(scenario)) {
      this.clear('The scenario changed, so the ensemble and its bands were dropped: run it again for the new settings.');
    }
  }

  /** Draws the bands on the charts and fills the table and the exports. */
  show() {
    const ens = this.ensemble;
    this.redraw();
    const csv = ens && this.runs.runsCsv();
    const out = $('ens-result');
    out.replaceChildren();
    if (!csv) return;
    out.append(ensembleTableElement(this.runs.table(), this.model.schemes));
    const files = document.createElement('p');
    files.className = 'exports';
    files.append(button('runs.csv', () => download(new Blob([csv], { type: 'text/csv' }), 'runs.csv'), 'One line per run: its seed, drawn values, status and metrics, as els ensemble writes it'));
    for (const s of ens.schemes) {
      files.append(' ', button(`bands-${s}.csv`, () => download(new Blob([this.runs.bandsCsv(s)], { type: 'text/csv' }), `bands-${s}.csv`), `The quantiles of q, e1 and τ over time for ${s}`));
    }
    if (ens.failures.length) {
      const failed = document.createElement('p');
      failed.className = 'field-error';
      failed.textContent = `${ens.failures.length} run(s) failed: ${ens.failures.slice(0, 3).join('; ')}`;
      out.append(failed);
    }
    out.append(files);
  }
}

/** The table of an ensemble: per scheme, the module's rows (the share that ran to
 *  the end, then each metric's median with its 5-95 % range). */
function ensembleTableElement(table, schemes) {
  const el = document.createElement('table');
  el.className = 'ensemble-table';
  el.createCaption().textContent = 'Median [5 %, 95 %] over the runs of each scheme';
  const head = el.createTHead().insertRow();
  const corner = document.createElement('th');
  corner.scope = 'col';
  corner.textContent = 'metric';
  head.append(corner);
  for (const t of table) {
    const th = document.createElement('th');
    th.scope = 'col';
    th.textContent = t.label;
    th.className = 'scheme-head';
    th.style.setProperty('--scheme', schemes.find((s) => s.name === t.scheme)?.color ?? 'currentColor');
    head.append(th);
  }
  const body = el.createTBody();
  const row = (label, cells) => {
    const tr = body.insertRow();
    const th = document.createElement('th');
    th.scope = 'row';
    th.textContent = label;
    tr.append(th);
    cells.forEach((text, i) => {
      const td = tr.insertCell();
      td.textContent = text;
      td.dataset.label = table[i].label;
    });
    return tr;
  };
  const names = [...new Set(table.flatMap((t) => t.rows.map((r) => r.name)))];
  for (const name of names) {
    const label = table.flatMap((t) => t.rows).find((r) => r.name === name).label;
    const tr = row(label, table.map((t) => t.rows.find((x) => x.name === name)?.text ?? '—'));
    tr.dataset.row = name;
  }
  return el;
}
