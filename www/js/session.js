// The run session: a change starts the schemes whose inputs changed in the worker
// pool at once (a newer change cancels the run in flight), reuses the others' last
// runs, and reports each scheme's status as its run arrives. It owns the runs, the
// charts' WASM handle and the main worker pool; what it does not draw itself it
// tells the parts above it through the handlers it is given. The page marks its
// timings with the User Timing API: `els:first-feedback` from the change to the
// first charts drawn with new data, `els:complete` to the last scheme drawn.
import { Charts } from '../pkg/els_playground.js';
import { $, fatal, note } from './dom.js';

/** Least time between two draws of partial curves, in ms. */
const PARTIAL_MS = 150;

/**
 * A run in progress, as far as its chunks have got: its columns grow by doubling, so
 * that a long run's chunks cost what they hold, not what came before them.
 */
class PartialRun {
  constructor() {
    this.length = 0;
    this.buffers = {};
    // Rows not yet handed to the charts.
    this.fresh = false;
  }

  /** Appends the chunk `rows` (name → Float64Array) that starts at row `from`;
   *  false for a chunk out of order, which is dropped. */
  append(from, rows) {
    if (from !== this.length) return false;
    const n = Object.values(rows)[0]?.length ?? 0;
    for (const [name, values] of Object.entries(rows)) {
      let buffer = this.buffers[name];
      if (!buffer || buffer.length < from + n) {
        const grown = new Float64Array(Math.max(1024, 2 * (from + n)));
        if (buffer) grown.set(buffer.subarray(0, from));
        buffer = grown;
        this.buffers[name] = buffer;
      }
      buffer.set(values, from);
    }
    this.length = from + n;
    this.fresh = true;
    return true;
  }

  /** The rows so far, column by column (views of the buffers), taken by the charts. */
  columns() {
    this.fresh = false;
    return Object.fromEntries(Object.entries(this.buffers).map(([name, b]) => [name, b.subarray(0, this.length)]));
  }
}

export class RunSession {
  /**
   * `model` is the scenario model and `runner` the main worker pool. `on` holds the
   * handlers of the parts above: inputs(errors) after each change is read,
   * invalid() when it cannot run, stopDrawing() before the runs being drawn are
   * replaced, scenario(scenario) before a run takes it,
   * charts(fresh) once the charts hold it (fresh: new charts for another plant),
   * started(schemes), redraw(firstShown) for the charts to be drawn again
   * (`firstShown()` called once the first of them are), and finished()
   * when every scheme has arrived.
   */
  constructor(model, runner, on) {
    this.model = model;
    this.runner = runner;
    this.on = on;
    this.results = new Map();
    // The last good run of each scheme with the inputs it read: a change elsewhere
    // (another scheme's gains, a scheme toggled) reuses it instead of simulating.
    this.reusable = new Map();
    this.errors = {};
    this.runs = 0;
  }

  /** True once every scheme of the latest change has arrived and been drawn. */
  get done() {
    return document.body.dataset.state === 'done';
  }

  /** Reads the scenario again and runs it, or says why it cannot run. */
  refresh() {
    // Each change is numbered: the work of an older one stops where it sees a newer.
    this.change = (this.change ?? 0) + 1;
    this.changedAt = performance.now();
    performance.mark('els:change');
    this.awaitingFeedback = true;
    const { scenario, errors } = this.model.scenario();
    this.errors = errors;
    this.on.inputs(errors);
    this.model.writeUrl();
    clearTimeout(this.timer);
    if (!scenario) {
      this.runner.cancel();
      document.body.dataset.state = 'invalid';
      $('progress').hidden = true;
      this.on.invalid();
      note(`Charts out of date: ${Object.values(errors).join('; ')}`);
      return;
    }
    // At once: a keystroke's run starts now, and the next keystroke cancels it.
    this.timer = setTimeout(() => this.run(scenario), 0);
  }

  async run(scenario) {
    const { change } = this;
    this.finishing = false;
    const schemes = this.model.enabledSchemes();
    const started = this.changedAt;
    const runStart = performance.now();
    this.scenarioUsed = scenario;
    // A draw of the runs before (and of charts about to be freed) goes no further.
    this.on.stopDrawing();
    this.on.scenario(scenario);
    // The charts keep the pins across runs; another plant needs new charts.
    const plant = this.model.plant.name;
    if (this.charts && this.chartsPlant === plant) {
      this.charts.setScenario(scenario);
      this.on.charts(false);
    } else {
      this.charts?.free();
      this.charts = new Charts(scenario);
      this.chartsPlant = plant;
      this.on.charts(true);
    }
    this.results = new Map();
    // Runs in progress, as far as they have got: scheme → a PartialRun.
    this.partial = new Map();
    this.statuses(schemes);
    const inputsKey = (s) => JSON.stringify(s.inputs.map((group) => scenario[group]));
    const keys = new Map(schemes.map((s) => [s.name, inputsKey(s)]));
    const reused = schemes.filter((s) => this.reusable.get(s.name)?.key === keys.get(s.name));
    for (const s of reused) this.accept(s.name, this.reusable.get(s.name).data);
    const fresh = schemes.filter((s) => !reused.includes(s));
    document.body.dataset.state = 'running';
    this.on.started(schemes.map((s) => s.name));
    const progress = new Map();
    const bar = $('progress');
    bar.hidden = fresh.length === 0;
    bar.value = 0;
    note(fresh.length ? `Simulating ${fresh.length === 1 ? 'one scheme' : `${fresh.length} schemes`}…` : 'Drawing…');
    const outcome = await this.runner.run(scenario, fresh.map((s) => s.name), {
      onProgress: (scheme, f) => {
        progress.set(scheme, f);
        bar.value = [...progress.values()].reduce((a, b) => a + b, 0) / fresh.length;
        this.statusOf(scheme, `running… ${Math.round(f * 100)} %`);
      },
      onChunk: (scheme, from, rows) => {
        // Append the new rows; the curves are drawn as far as they have got.
        if (!this.partial.has(scheme)) this.partial.set(scheme, new PartialRun());
        if (this.partial.get(scheme).append(from, rows)) this.scheduleDraw();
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
    // The last draw, of every run complete: no partial one starts after it.
    this.finishing = true;
    // Every scheme was reused or finished before a frame was drawn: this is the first.
    await this.on.redraw(() => this.feedback(change));
    if (change !== this.change) return;
    const drawn = performance.now();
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
    const dropped = this.model.takeDroppedNote();
    note(dropped ? `${done} ${dropped}` : done);
    $('timing').textContent = `${fresh.length} scheme(s) simulated${unchanged}, drawn in ${Math.round(drawn - started)} ms.`;
    document.body.dataset.state = 'done';
    this.on.finished();
  }

  /** Takes the finished run `data` of `scheme` into the results and charts. */
  accept(scheme, data) {
    this.partial?.delete(scheme);
    this.results.set(scheme, data);
    // With its metrics: the charts' "what to look for" lines say how it ended.
    this.charts.setRun(scheme, data.columns, data.end);
    const m = data.metrics;
    // The module words the status ("ran the 40 s", or when and why it stopped).
    this.statusOf(scheme, m.plain, m.status);
  }

  /** Draws the curves as far as the runs have got: the first time at once, then
   *  at most every PARTIAL_MS after the last draw ended (one at a time: rows that
   *  come during a draw are drawn by the next), so that drawing leaves the cores to
   *  the runs. */
  scheduleDraw() {
    if (this.drawPending) {
      this.drawAgain = true;
      return;
    }
    this.drawPending = true;
    this.drawAgain = false;
    const { change } = this;
    const wait = this.awaitingFeedback ? 0 : Math.max(0, (this.drawnAt ?? 0) + PARTIAL_MS - performance.now());
    // A task of its own, not an animation frame's callback: the frame that shows
    // the new charts then lays them out and paints them in another task.
    setTimeout(async () => {
      if (change === this.change && !this.finishing && document.body.dataset.state === 'running') {
        await this.on.redraw(() => this.feedback(change));
      }
      this.drawPending = false;
      this.drawnAt = performance.now();
      if (this.drawAgain) this.scheduleDraw();
    }, wait);
  }

  /** Marks the first charts drawn with the data of change number `change`. */
  feedback(change) {
    if (!this.awaitingFeedback || change !== this.change) return;
    this.awaitingFeedback = false;
    performance.measure('els:first-feedback', 'els:change');
  }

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
  }

  statusOf(scheme, text, kind = 'running') {
    const li = $('statuses').querySelector(`li[data-scheme="${scheme}"]`);
    if (!li) return;
    li.dataset.status = kind;
    li.querySelector('span').textContent = text;
  }

  enabledWithResults() {
    return this.model.schemes.filter((s) => this.results.has(s.name));
  }

  /** Hands the charts the rows of the runs in progress that came since they were
   *  last drawn: once per draw, not once per chunk. */
  syncPartial() {
    for (const [scheme, run] of this.partial ?? []) {
      if (run.fresh) this.charts.setRun(scheme, run.columns());
    }
  }

  /** The schemes with a finished run or one in progress, in the page's order. */
  enabledWithCurves() {
    return this.model.schemes.filter((s) => this.results.has(s.name) || this.partial?.has(s.name));
  }

  /** The session as a course page reads it: the scenario, the statuses and the
   *  metrics, the schemes in the page's order (not the order their runs came in). */
  snapshot() {
    const { state, plant } = this.model;
    const runs = this.enabledWithResults().map((s) => [s.name, this.results.get(s.name)]);
    const metrics = Object.fromEntries(runs.map(([name, run]) => [name, run.metrics]));
    const statuses = Object.fromEntries(runs.map(([name, run]) => [name, run.metrics.plain]));
    return {
      state: document.body.dataset.state,
      preset: state.preset,
      plant: plant.name,
      schemes: state.schemes,
      changed: state.overrides,
      errors: this.errors,
      scenario: this.scenarioUsed ?? null,
      statuses,
      metrics,
    };
  }
}
