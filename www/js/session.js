// Runs and their reuse: a change starts the schemes whose inputs changed in the
// worker pool at once (a newer change cancels the run in flight), reuses the
// others' last runs, and reports each scheme's status as its run arrives. The page
// marks its timings with the User Timing API: `els:first-feedback` from the change
// to the first charts drawn with new data, `els:complete` to the last scheme drawn.
import { Charts } from '../pkg/els_playground.js';
import { $, fatal } from './dom.js';

/** Least time between two draws of partial curves, in ms. */
const PARTIAL_MS = 150;
/** Quiet time after the last keystroke before input errors are announced, in ms. */
const ANNOUNCE_MS = 900;

/** Methods of the page's App. */
export const session = {
  refresh() {
    this.changedAt = performance.now();
    performance.mark('els:change');
    this.awaitingFeedback = true;
    const p = this.preset();
    const note = $('preset-note');
    note.hidden = false;
    note.replaceChildren();
    const link = document.createElement('a');
    link.href = 'docs/reproduction.md';
    link.textContent = 'Read the reproduction study.';
    // On a phone the note is one line until "more" opens it.
    const more = document.createElement('button');
    more.type = 'button';
    more.className = 'more phone-only';
    more.textContent = this.noteOpen ? 'less' : 'more';
    more.setAttribute('aria-expanded', String(Boolean(this.noteOpen)));
    more.addEventListener('click', () => {
      this.noteOpen = !this.noteOpen;
      note.classList.toggle('open', this.noteOpen);
      more.textContent = this.noteOpen ? 'less' : 'more';
      more.setAttribute('aria-expanded', String(this.noteOpen));
    });
    const text = document.createElement('span');
    text.className = 'note-text';
    text.append(p.description + ' ', link);
    note.classList.toggle('open', Boolean(this.noteOpen));
    note.append(text, more);
    $('preset').value = p.name;
    const { scenario, errors } = this.scenario();
    this.errors = errors;
    this.controls.show(this.texts(), errors, this.presetTexts(), p.name);
    this.announce(Object.values(errors));
    this.writeUrl();
    clearTimeout(this.timer);
    if (!scenario) {
      this.runner.cancel();
      document.body.dataset.state = 'invalid';
      $('progress').hidden = true;
      this.renderPins();
      this.note(`Charts out of date: ${Object.values(errors).join('; ')}`);
      return;
    }
    // At once: a keystroke's run starts now, and the next keystroke cancels it.
    this.timer = setTimeout(() => this.run(scenario), 0);
  },

  async run(scenario) {
    const schemes = this.schemes.filter((s) => this.state.schemes.includes(s.name));
    const started = this.changedAt;
    const runStart = performance.now();
    this.scenarioUsed = scenario;
    this.checkEnsembleScenario(scenario);
    // The charts keep the pins across runs; another plant needs new charts.
    if (this.charts && this.chartsPlant === this.plant.name) {
      this.charts.setScenario(scenario);
      this.relabelPins();
    } else {
      this.charts?.free();
      this.charts = new Charts(scenario);
      this.chartsPlant = this.plant.name;
      for (const pin of this.shownPins()) this.showPin(pin);
    }
    this.results = new Map();
    // Runs in progress, as far as they have got: scheme → columns.
    this.partial = new Map();
    this.statuses(schemes);
    const inputsKey = (s) => JSON.stringify(s.inputs.map((group) => scenario[group]));
    const keys = new Map(schemes.map((s) => [s.name, inputsKey(s)]));
    const reused = schemes.filter((s) => this.reusable.get(s.name)?.key === keys.get(s.name));
    for (const s of reused) this.accept(s.name, this.reusable.get(s.name).data);
    const fresh = schemes.filter((s) => !reused.includes(s));
    document.body.dataset.state = 'running';
    this.emit('run-started', { schemes: schemes.map((s) => s.name) });
    this.renderPins();
    const progress = new Map();
    const bar = $('progress');
    bar.hidden = fresh.length === 0;
    bar.value = 0;
    this.note(fresh.length ? `Simulating ${fresh.length === 1 ? 'one scheme' : `${fresh.length} schemes`}…` : 'Drawing…');
    const outcome = await this.runner.run(scenario, fresh.map((s) => s.name), {
      onProgress: (scheme, f) => {
        progress.set(scheme, f);
        bar.value = [...progress.values()].reduce((a, b) => a + b, 0) / fresh.length;
        this.statusOf(scheme, `running… ${Math.round(f * 100)} %`);
      },
      onChunk: (scheme, from, rows) => {
        // Append the new rows and draw the curves as far as they have got.
        const have = this.partial.get(scheme) ?? {};
        if ((have.t?.length ?? 0) !== from) return;
        const grown = {};
        for (const [name, values] of Object.entries(rows)) {
          const old = have[name] ?? new Float64Array(0);
          const all = new Float64Array(old.length + values.length);
          all.set(old);
          all.set(values, old.length);
          grown[name] = all;
        }
        this.partial.set(scheme, grown);
        this.charts.setRun(scheme, grown);
        this.scheduleDraw();
      },
      onResult: (scheme, data) => {
        if (scheme === null) return fatal(data.message);
        progress.set(scheme, 1);
        if (data.type === 'failed') {
          this.statusOf(scheme, `failed: ${data.message}`, 'failed');
          return;
        }
        this.reusable.set(scheme, { key: keys.get(scheme), data });
        this.accept(scheme, data);
        // Show each scheme as it arrives; the slowest one need not hold up the rest.
        this.scheduleDraw();
      },
    });
    if (outcome.cancelled) return;
    bar.hidden = true;
    const simulated = performance.now();
    this.draw();
    const drawn = performance.now();
    if (this.awaitingFeedback) {
      // Every scheme was reused or finished before a frame was drawn: this is the first.
      this.awaitingFeedback = false;
      performance.measure('els:first-feedback', 'els:change');
    }
    performance.measure('els:complete', 'els:change');
    this.runs += 1;
    window.__els = {
      runs: this.runs,
      totalMs: drawn - started,
      startMs: runStart - started,
      simulateMs: simulated - runStart,
      drawMs: drawn - simulated,
      schemeMs: Object.fromEntries(fresh.filter((s) => this.results.has(s.name)).map((s) => [s.name, this.results.get(s.name).ms])),
      reused: reused.map((s) => s.name),
    };
    const unchanged = reused.length ? `, ${reused.length} unchanged run(s) reused` : '';
    const done = schemes.length ? 'Up to date.' : 'No scheme is selected: tick one under Schemes to see its runs.';
    this.note(this.droppedNote ? `${done} ${this.droppedNote}` : done);
    this.droppedNote = null;
    $('timing').textContent = `${fresh.length} scheme(s) simulated${unchanged}, drawn in ${Math.round(drawn - started)} ms.`;
    document.body.dataset.state = 'done';
    const { metrics, statuses } = this.snapshot();
    this.emit('run-finished', { metrics, statuses });
    this.renderPins();
    await this.simulatePins();
    this.renderPins();
    this.runLinked();
  },

  /** Runs the ensemble and the map a permalink defined, once. */
  runLinked() {
    if (document.body.dataset.state !== 'done' || !this.linked) return;
    const { ensemble, map } = this.linked;
    this.linked = null;
    if (ensemble) this.runEnsemble();
    if (map) this.runMap();
  },

  /** Takes the finished run `data` of `scheme` into the results and charts. */
  accept(scheme, data) {
    this.partial?.delete(scheme);
    this.results.set(scheme, data);
    // With its metrics: the charts' "what to look for" lines say how it ended.
    this.charts.setRun(scheme, data.columns, data.metrics);
    const m = data.metrics;
    // The module words the status ("ran the 40 s", or when and why it stopped).
    this.statusOf(scheme, m.plain, m.status);
  },

  /** Draws the curves as far as the runs have got on the next frame: the first
   *  time at once, then at most every PARTIAL_MS, so that drawing leaves the cores
   *  to the runs. */
  /** Says the input errors to a screen reader once typing pauses, not per keystroke. */
  announce(messages) {
    clearTimeout(this.announceTimer);
    this.announceTimer = setTimeout(() => {
      const text = messages.join(' ');
      if (text !== this.announced) $('announce').textContent = text;
      this.announced = text;
    }, ANNOUNCE_MS);
  },

  scheduleDraw() {
    if (this.drawPending) return;
    this.drawPending = true;
    const wait = this.awaitingFeedback ? 0 : Math.max(0, (this.drawnAt ?? 0) + PARTIAL_MS - performance.now());
    setTimeout(() => requestAnimationFrame(() => {
      this.drawPending = false;
      if (document.body.dataset.state === 'running') this.draw();
      this.drawnAt = performance.now();
      if (this.awaitingFeedback) {
        this.awaitingFeedback = false;
        performance.measure('els:first-feedback', 'els:change');
      }
    }), wait);
  },

  statuses(schemes) {
    const list = $('statuses');
    list.replaceChildren();
    for (const s of schemes) {
      const li = document.createElement('li');
      li.dataset.scheme = s.name;
      li.style.setProperty('--scheme', s.color);
      const name = document.createElement('strong');
      name.textContent = `${s.label}: `;
      const text = document.createElement('span');
      text.textContent = 'queued';
      li.append(name, text);
      list.append(li);
    }
  },

  statusOf(scheme, text, kind = 'running') {
    const li = $('statuses').querySelector(`li[data-scheme="${scheme}"]`);
    if (!li) return;
    li.dataset.status = kind;
    li.querySelector('span').textContent = text;
  },

  enabledWithResults() {
    return this.schemes.filter((s) => this.results.has(s.name));
  },

  /** The schemes with a finished run or one in progress, in the page's order. */
  enabledWithCurves() {
    return this.schemes.filter((s) => this.results.has(s.name) || this.partial?.has(s.name));
  },
};
