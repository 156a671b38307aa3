// The run view: the charts of the session's runs (overlaid or side by side, in the
// chosen time window), the metrics table, the legend of the plant's view, the
// downloads and the cursor, drawn again as runs, pins and bands arrive.
import { $, nextTask, note } from './dom.js';
import { Plots } from './plots.js';
import { Player } from './player.js';
import { renderMetrics } from './metrics.js';
import { buildExports } from './exports.js';

export class RunView {
  /** Draws the runs of `session` on the scenario of `model` with `pins`; `onTheme()`
   *  redraws the other pictures when the colour scheme changes, and `edit(path,
   *  value)` changes a field the way the controls do (a change a chart offers). */
  constructor(model, session, pins, onTheme, edit) {
    this.model = model;
    this.session = session;
    this.pins = pins;
    this.plots = new Plots($('plots'), {
      error: note,
      hover: (t) => this.player.hover(t),
      window: (from, to) => this.setWindow(from, to),
      reset: () => this.setWindow(null),
      // A change a chart offers is one the reader could make at the field.
      mayOffer: (path) => model.fieldByPath.has(path) && model.mayChange(path, 'student'),
      edit,
      // The charts, the rate study and the map take the new colour scheme.
      theme: () => {
        this.draw();
        onTheme();
      },
      scale: (signal, scale) => {
        const { state } = this.model;
        const fallback = this.model.entry().scales.get(signal);
        if (scale === fallback) delete state.scales[signal];
        else state.scales[signal] = scale;
        this.model.writeUrl();
        this.draw();
      },
    });
    this.player = new Player(session, this.plots);
  }

  /** Draws the charts and what goes with them; resolves once all of it is drawn
   *  (with the newer draw's, if one took over). `firstShown()`, if given, is called
   *  once the first charts are. */
  draw(firstShown) {
    this.draws = (this.draws ?? 0) + 1;
    this.drawing = this.paint(this.draws, firstShown);
    return this.drawing;
  }

  async paint(draw, firstShown) {
    const { model, session, pins } = this;
    const { state } = model;
    if (!session.charts) return;
    session.syncPartial();
    let shown = session.enabledWithResults();
    // Curves include the runs still in progress, drawn as far as they have got.
    const names = session.enabledWithCurves().map((s) => s.name);
    const signals = (state.embed || state.lesson) && state.plots ? state.plots.filter((p) => model.signals.includes(p)) : model.signals;
    const partial = names.length > shown.length;
    // While runs stream in, the axis spans the horizon and the curves grow along it.
    const window = this.timeWindow() ?? (partial ? [0, session.scenarioUsed.sim.t_f] : null);
    const bounded = model.entry().bounded;
    if (names.length) {
      this.plotWidth ??= $('plots').clientWidth;
      await this.plots.render(session.charts, { signals, schemes: names, view: state.view, window, scales: state.scales, bounded, available: this.plotWidth || 800, shown: firstShown });
      if (draw !== this.draws) return this.drawing;
      // The room the charts' area held until they came (style.css) is theirs now.
      $('plots').classList.remove('awaiting');
      // What goes with the charts, in a task of its own.
      await nextTask();
      if (draw !== this.draws) return this.drawing;
      shown = session.enabledWithResults();
    } else {
      this.plots.clear();
      const empty = document.createElement('p');
      empty.className = 'empty';
      empty.textContent = state.schemes.length
        ? 'The runs are starting…'
        : 'No scheme is selected: tick one under Schemes to see its runs here.';
      $('plots').append(empty);
    }
    renderMetrics($('metrics'), session.enabledWithCurves(), session.results, pins.shown().map((p) => ({ label: pins.label(p), results: p.results })));
    pins.render();
    $('metrics-section').dataset.partial = String(partial);
    $('metrics-note').textContent = partial ? 'Partial: some runs are still in progress.' : '';
    buildExports(shown, session, pins);
    this.player.setEnd(Math.max(0, ...shown.map((s) => session.results.get(s.name).metrics.t_end)));
    const legend = $('arm-legend');
    legend.replaceChildren();
    for (const s of shown) {
      const item = document.createElement('span');
      item.className = 'legend-item';
      item.style.setProperty('--scheme', s.color);
      const m = session.results.get(s.name).metrics;
      item.dataset.scheme = s.name;
      item.textContent = m.stopped ? `${s.label} (${m.stopped}, ×)` : s.label;
      legend.append(item);
    }
    const ref = document.createElement('span');
    ref.className = 'legend-item reference';
    ref.textContent = 'desired pose q_d';
    legend.append(ref);
    // The vessel's hull is drawn at a size that shows, not at the ship's length.
    if (session.charts.plantView().kind === 'vessel') {
      const scale = document.createElement('span');
      scale.className = 'legend-note';
      scale.textContent = 'paths to scale (north up, east right); hulls not to scale';
      legend.append(scale);
    }
  }

  /** Stops the draw in progress, if any, where it stands (its charts stay as far as
   *  they were drawn): the runs it was drawing are being replaced. */
  stop() {
    this.draws = (this.draws ?? 0) + 1;
    this.plots.cancel();
  }

  /** The chosen time window as [from, to], or null for the whole run; a window that
   *  cannot be read is reported and ignored. */
  timeWindow() {
    const { window } = this.model.state;
    if (!window) return null;
    const [a, b] = window.split(',').map((s) => (s === '' ? NaN : Number(s)));
    const end = Number.isFinite(b) ? b : Math.max(0, ...[...this.session.results.values()].map((r) => r.metrics.t_end));
    if (!(Number.isFinite(a) && a >= 0 && end > a)) {
      note(`Time window "${window}": the start must be ≥ 0 and before the end; showing the whole run.`);
      return null;
    }
    return [a, end];
  }

  /** Shows the time window [from, to] on every chart, or the whole run when `from`
   *  is null; the window's fields show it too. */
  setWindow(from, to) {
    const text = (t) => String(Number(t.toPrecision(6)));
    $('t-from').value = from === null ? '' : text(from);
    $('t-to').value = from === null ? '' : text(to);
    this.model.state.window = from === null ? null : `${text(from)},${text(to)}`;
    this.model.writeUrl();
    this.draw();
  }

  /** Takes the charts' area's new `width` (read in a ResizeObserver, when the page
   *  is laid out already) and draws again once it has settled. */
  onResize(width) {
    const before = this.plotWidth ?? width;
    this.plotWidth = width;
    if (this.session.results.size && Math.abs(width - before) > 40) {
      clearTimeout(this.resizeTimer);
      this.resizeTimer = setTimeout(() => this.draw(), 150);
    }
  }
}
