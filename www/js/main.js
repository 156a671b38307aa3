// The playground page: builds the controls from the WASM module's metadata, keeps
// the scenario and view in the URL, runs the schemes in workers and draws the
// results. Nothing from the URL, a file or a run is ever inserted as HTML. The App's
// methods live in one module per concern: the scenario model (model.js), the
// toolbar and controls (toolbar.js), runs and their reuse (session.js), exports
// (exports.js) and the player (player.js).
import init, { schemes as schemeList, plants as plantList, fields as fieldList, presets as presetList, Charts } from '../pkg/els_playground.js';
import { $, fatal } from './dom.js';
import { readState } from './state.js';
import { Runner } from './runner.js';
import { Plots } from './plots.js';
import { Arm } from './arm.js';
import { VesselView } from './vessel.js';
import { renderMetrics } from './metrics.js';
import { model } from './model.js';
import { toolbar } from './toolbar.js';
import { session } from './session.js';
import { exports } from './exports.js';
import { player } from './player.js';
import { pins } from './pins.js';
import { rates } from './rates.js';
import { embed } from './embed.js';
import { explorer } from './explorer.js';
import { robustness } from './robustness.js';
import { maps } from './maps.js';

async function loadModule() {
  const url = new URL('../pkg/els_playground_bg.wasm', import.meta.url);
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url.pathname} answered ${response.status}`);
  try {
    return await WebAssembly.compileStreaming(response.clone());
  } catch {
    return WebAssembly.compile(await response.arrayBuffer()); // a host without the wasm MIME type
  }
}

class App {
  constructor(module) {
    this.module = module;
    this.schemes = schemeList();
    this.plants = plantList();
    this.presets = presetList();
    // Per plant: its fields, the signals its charts show, and its presets.
    this.catalog = new Map(this.plants.map((plant) => {
      const presets = this.presets.filter((p) => p.plant === plant.name);
      const probe = new Charts(presets[0].scenario);
      const info = probe.signals();
      probe.free();
      const signals = info.map((s) => s.name);
      const bounded = new Set(info.filter((s) => s.bounded).map((s) => s.name));
      const scales = new Map(info.map((s) => [s.name, s.scale]));
      return [plant.name, { plant, fields: fieldList(plant.name), signals, bounded, scales, presets }];
    }));
    const everywhere = (pick) => [...new Set([...this.catalog.values()].flatMap(pick))];
    // The names a URL may use, to read it now and after Back or Forward.
    this.stateNames = {
      fieldPaths: everywhere((c) => c.fields.map((f) => f.path)),
      schemeNames: this.schemes.map((s) => s.name),
      presetNames: this.presets.map((p) => p.name),
      signalNames: everywhere((c) => c.signals),
      plantNames: this.plants.map((p) => p.name),
    };
    this.state = readState(location, this.stateNames);
    this.resolvePreset();
    this.results = new Map();
    // The last good run of each scheme with the inputs it read: a change elsewhere
    // (another scheme's gains, a scheme toggled) reuses it instead of simulating.
    this.reusable = new Map();
    this.errors = {};
    this.cursor = 0;
    this.playing = false;
    this.runs = 0;
    this.runner = new Runner(module, Math.min(navigator.hardwareConcurrency || 2, 5));
    this.plots = new Plots($('plots'), {
      error: (m) => this.note(m),
      hover: (t) => { if (!this.playing) this.moveCursor(Math.min(t, this.tEnd)); },
      window: (from, to) => this.setWindow(from, to),
      reset: () => this.setWindow(null),
      // The charts, the rate study and the map take the new colour scheme.
      theme: () => { this.draw(); this.showRateReport(); this.drawMap(); },
      scale: (signal, scale) => {
        const fallback = this.catalog.get(this.plant.name).scales.get(signal);
        if (scale === fallback) delete this.state.scales[signal];
        else this.state.scales[signal] = scale;
        this.writeUrl();
        this.draw();
      },
    });
    this.views = { two_link_arm: new Arm($('arm-canvas')), vessel: new VesselView($('arm-canvas')) };
  }

  start() {
    this.buildToolbar();
    this.buildSchemeToggles();
    this.buildFieldControls();
    this.applyEmbed();
    this.buildArmControls();
    this.buildPins();
    this.buildRateStudy();
    this.buildEnsemble();
    this.buildMap();
    // A link's ensemble and map run once the first runs are done.
    this.linked = { ensemble: Boolean(this.state.ensemble), map: Boolean(this.state.map) };
    if (this.state.ignored.length) this.note(`Ignored unknown link parameters: ${this.state.ignored.join(', ')}`);
    this.buildEmbedApi();
    this.refresh();
    new ResizeObserver(() => this.onResize()).observe($('plots'));
  }

  note(message) {
    $('run-state').textContent = message;
  }

  draw() {
    if (!this.charts) return;
    const shown = this.enabledWithResults();
    // Curves include the runs still in progress, drawn as far as they have got.
    const names = this.enabledWithCurves().map((s) => s.name);
    const signals = this.state.embed && this.state.plots ? this.state.plots.filter((p) => this.signals.includes(p)) : this.signals;
    const partial = names.length > shown.length;
    // While runs stream in, the axis spans the horizon and the curves grow along it.
    const window = this.timeWindow() ?? (partial ? [0, this.scenarioUsed.sim.t_f] : null);
    const bounded = this.catalog.get(this.plant.name).bounded;
    if (names.length) {
      this.plots.render(this.charts, { signals, schemes: names, view: this.state.view, window, scales: this.state.scales, bounded });
    } else {
      this.plots.clear();
      const empty = document.createElement('p');
      empty.className = 'empty';
      empty.textContent = this.state.schemes.length
        ? 'The runs are starting…'
        : 'No scheme is selected: tick one under Schemes to see its runs here.';
      $('plots').append(empty);
    }
    this.plotWidth = $('plots').clientWidth;
    renderMetrics($('metrics'), this.enabledWithCurves(), this.results, this.shownPins().map((p) => ({ label: this.pinLabel(p), results: p.results })));
    this.renderPins();
    $('metrics-section').dataset.partial = String(partial);
    $('metrics-note').textContent = partial ? 'Partial: some runs are still in progress.' : '';
    this.buildExports(shown);
    this.tEnd = Math.max(0, ...shown.map((s) => this.results.get(s.name).metrics.t_end));
    this.cursor = Math.min(this.cursor, this.tEnd);
    this.moveCursor(this.cursor);
    const legend = $('arm-legend');
    legend.replaceChildren();
    for (const s of shown) {
      const item = document.createElement('span');
      item.className = 'legend-item';
      item.style.setProperty('--scheme', s.color);
      const m = this.results.get(s.name).metrics;
      item.dataset.scheme = s.name;
      item.textContent = m.status === 'ok' ? s.label : `${s.label} (stopped at ${Number(m.t_end.toPrecision(4))} s, ×)`;
      legend.append(item);
    }
    const ref = document.createElement('span');
    ref.className = 'legend-item reference';
    ref.textContent = 'desired pose q_d';
    legend.append(ref);
  }

  /** The chosen time window as [from, to], or null for the whole run; a window that
   *  cannot be read is reported and ignored. */
  timeWindow() {
    if (!this.state.window) return null;
    const [a, b] = this.state.window.split(',').map((s) => (s === '' ? NaN : Number(s)));
    const end = Number.isFinite(b) ? b : Math.max(0, ...[...this.results.values()].map((r) => r.metrics.t_end));
    if (!(Number.isFinite(a) && a >= 0 && end > a)) {
      this.note(`Time window "${this.state.window}": the start must be ≥ 0 and before the end; showing the whole run.`);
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
    this.state.window = from === null ? null : `${text(from)},${text(to)}`;
    this.writeUrl();
    this.draw();
  }

  onResize() {
    const width = $('plots').clientWidth;
    if (this.results.size && Math.abs(width - (this.plotWidth ?? width)) > 40) {
      clearTimeout(this.resizeTimer);
      this.resizeTimer = setTimeout(() => this.draw(), 150);
    }
  }
}

Object.assign(App.prototype, model, toolbar, session, exports, player, pins, rates, embed, explorer, robustness, maps);

async function boot() {
  let module;
  try {
    module = await loadModule();
    await init({ module_or_path: module });
  } catch (err) {
    fatal(`The simulator (WebAssembly) failed to load: ${err.message ?? err}. Serve the page over http(s) with its pkg/ folder (npm start).`);
    return;
  }
  try {
    new App(module).start();
  } catch (err) {
    fatal(`The playground failed to start: ${err.message ?? err}`);
  }
}

window.addEventListener('error', (e) => fatal(`Unexpected error: ${e.message}`));
window.addEventListener('unhandledrejection', (e) => fatal(`Unexpected error: ${e.reason?.message ?? e.reason}`));
boot();
