// The playground page: builds the controls from the WASM module's metadata, keeps
// the scenario and view in the URL, runs the schemes in workers and draws the
// results. Nothing from the URL, a file or a run is ever inserted as HTML.
import init, { schemes as schemeList, plants as plantList, fields as fieldList, presets as presetList, validateScenario, Charts } from '../pkg/els_playground.js';
import { readState, writeHash, setPath, getPath } from './state.js';
import { buildControls, parseField, fieldText } from './controls.js';
import { Runner } from './runner.js';
import { Plots, download } from './plots.js';
import { Arm } from './arm.js';
import { VesselView } from './vessel.js';
import { renderMetrics } from './metrics.js';

const $ = (id) => document.getElementById(id);
const DEBOUNCE_MS = 80;

function fatal(message) {
  const box = $('fatal');
  box.hidden = false;
  box.textContent = message;
  $('run-state').textContent = 'The simulator is not available.';
  document.body.dataset.state = 'error';
}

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
      const signals = probe.signals().map((s) => s.name);
      probe.free();
      return [plant.name, { plant, fields: fieldList(plant.name), signals, presets }];
    }));
    const everywhere = (pick) => [...new Set([...this.catalog.values()].flatMap(pick))];
    this.state = readState(location, {
      fieldPaths: everywhere((c) => c.fields.map((f) => f.path)),
      schemeNames: this.schemes.map((s) => s.name),
      presetNames: this.presets.map((p) => p.name),
      signalNames: everywhere((c) => c.signals),
      plantNames: this.plants.map((p) => p.name),
    });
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
    this.plots = new Plots($('plots'), (m) => this.note(m));
    this.views = { two_link_arm: new Arm($('arm-canvas')), vessel: new VesselView($('arm-canvas')) };
  }

  /** The preset a link asked for; a plant without a preset opens its first one. */
  resolvePreset() {
    const { state } = this;
    const named = this.presets.find((p) => p.name === state.preset);
    if (named) {
      if (state.plant && state.plant !== named.plant) state.ignored.push(`plant=${state.plant} (the preset ${named.name} is for ${named.plant})`);
    } else {
      state.preset = (this.catalog.get(state.plant) ?? this.catalog.get('two_link_arm')).presets[0].name;
    }
    state.plant = this.preset().plant;
    this.usePlant(state.plant);
    // Fields of another plant cannot be set on this one.
    for (const path of Object.keys(state.overrides)) {
      if (!this.fieldByPath.has(path)) {
        state.ignored.push(path);
        delete state.overrides[path];
      }
    }
  }

  /** Takes the fields, signals and presets of the plant called `name`. */
  usePlant(name) {
    const entry = this.catalog.get(name);
    this.plant = entry.plant;
    this.fields = entry.fields;
    this.signals = entry.signals;
    this.fieldByPath = new Map(this.fields.map((f) => [f.path, f]));
  }

  preset() {
    return this.presets.find((p) => p.name === this.state.preset);
  }

  start() {
    this.buildToolbar();
    this.buildSchemeToggles();
    this.buildFieldControls();
    this.applyEmbed();
    this.buildArmControls();
    if (this.state.ignored.length) this.note(`Ignored unknown link parameters: ${this.state.ignored.join(', ')}`);
    this.refresh(true);
    new ResizeObserver(() => this.onResize()).observe($('plots'));
  }

  note(message) {
    $('run-state').textContent = message;
  }

  buildFieldControls() {
    const source = this.plant.name === 'two_link_arm' ? 'paper' : 'default';
    this.controls = buildControls($('field-groups'), this.fields, this.plant.dofs, (path, text) => this.edit(path, text), source);
    this.fillPresets();
    $('plant').value = this.plant.name;
    $('arm-canvas').setAttribute('aria-label', `${this.plant.label} at the cursor time`);
  }

  fillPresets() {
    const select = $('preset');
    select.replaceChildren();
    for (const p of this.catalog.get(this.plant.name).presets) {
      const o = document.createElement('option');
      o.value = p.name;
      o.textContent = `${p.name}: ${p.title}`;
      select.append(o);
    }
    select.value = this.state.preset;
  }

  buildToolbar() {
    const plant = $('plant');
    for (const p of this.plants) {
      const o = document.createElement('option');
      o.value = p.name;
      o.textContent = p.label;
      plant.append(o);
    }
    plant.addEventListener('change', () => {
      this.state.plant = plant.value;
      this.state.preset = this.catalog.get(plant.value).presets[0].name;
      this.state.overrides = {};
      this.usePlant(plant.value);
      this.buildFieldControls();
      this.limitControls();
      this.refresh(true);
    });
    const select = $('preset');
    select.addEventListener('change', () => {
      this.state.preset = select.value;
      this.state.overrides = {};
      this.refresh(true);
    });
    for (const radio of document.querySelectorAll('input[name=view]')) {
      radio.checked = radio.value === this.state.view;
      radio.addEventListener('change', () => {
        this.state.view = radio.value;
        this.writeUrl();
        this.draw();
      });
    }
    const from = $('t-from');
    const to = $('t-to');
    if (this.state.window) [from.value, to.value] = this.state.window.split(',');
    const applyWindow = () => {
      this.state.window = from.value.trim() || to.value.trim() ? `${from.value.trim() || '0'},${to.value.trim()}` : null;
      this.writeUrl();
      this.draw();
    };
    from.addEventListener('change', applyWindow);
    to.addEventListener('change', applyWindow);
    $('t-full').addEventListener('click', () => {
      from.value = '';
      to.value = '';
      applyWindow();
    });
    $('copy-link').addEventListener('click', async () => {
      this.writeUrl();
      try {
        await navigator.clipboard.writeText(location.href);
        this.note('Permalink copied to the clipboard.');
      } catch {
        this.note(`Permalink: ${location.href}`);
      }
    });
  }

  buildSchemeToggles() {
    const box = $('scheme-toggles');
    for (const s of this.schemes) {
      const label = document.createElement('label');
      label.className = 'scheme-toggle';
      label.style.setProperty('--scheme', s.color);
      const input = document.createElement('input');
      input.type = 'checkbox';
      input.value = s.name;
      input.checked = this.state.schemes.includes(s.name);
      input.addEventListener('change', () => {
        this.state.schemes = this.schemes.map((x) => x.name).filter((n) => box.querySelector(`input[value="${n}"]`).checked);
        this.refresh(false);
      });
      const swatch = document.createElement('span');
      swatch.className = 'swatch';
      swatch.setAttribute('aria-hidden', 'true');
      label.append(input, swatch, ` ${s.label}`);
      box.append(label);
    }
  }

  /** In an embed, shows only the fields `controls=` names. */
  limitControls() {
    const { embed, controls } = this.state;
    if (embed) this.controls.only(controls ? controls.filter((c) => c !== 'schemes') : []);
  }

  applyEmbed() {
    const { embed, controls, plots } = this.state;
    document.body.classList.toggle('embed', embed);
    if (!embed) return;
    $('controls').hidden = !controls;
    $('scheme-toggles').hidden = !(controls ?? []).includes('schemes');
    this.limitControls();
    if (plots) {
      $('arm-section').hidden = !plots.includes('arm');
      $('metrics-section').hidden = !plots.includes('metrics');
      $('statuses').hidden = !plots.includes('status');
    }
    // Tell an embedding page how tall we are, so its iframe can fit us.
    if (window.parent !== window) {
      const post = () => window.parent.postMessage({ type: 'els-playground:height', height: document.documentElement.scrollHeight }, '*');
      new ResizeObserver(post).observe(document.body);
      post();
    }
  }

  /** The text each field shows: the override, or the preset's value. */
  texts() {
    const scenario = this.preset().scenario;
    const out = {};
    for (const f of this.fields) out[f.path] = this.state.overrides[f.path] ?? fieldText(f, getPath(scenario, f.path));
    return out;
  }

  edit(path, text) {
    const spec = this.fieldByPath.get(path);
    const presetText = fieldText(spec, getPath(this.preset().scenario, path));
    if (text === presetText) delete this.state.overrides[path];
    else this.state.overrides[path] = text;
    this.refresh(false);
  }

  /** Builds the scenario from preset and overrides; null with `this.errors` set when invalid. */
  scenario() {
    const scenario = structuredClone(this.preset().scenario);
    const errors = {};
    for (const [path, text] of Object.entries(this.state.overrides)) {
      const r = parseField(this.fieldByPath.get(path), text, this.plant.dofs.length);
      if (r.error) errors[path] = r.error;
      else setPath(scenario, path, r.value);
    }
    if (Object.keys(errors).length === 0) {
      try {
        return { scenario: validateScenario(scenario), errors };
      } catch (err) {
        // The module names the field; an element of a per-DOF field is shown at the field.
        const path = String(err.field ?? '').replace(/\[\d+\]$/, '');
        errors[this.fieldByPath.has(path) ? path : 'sim.t_f'] = String(err.message ?? err);
      }
    }
    return { scenario: null, errors };
  }

  writeUrl() {
    history.replaceState(null, '', writeHash(this.state));
  }

  refresh(immediate) {
    this.changedAt = performance.now();
    const p = this.preset();
    const note = $('preset-note');
    note.hidden = false;
    note.replaceChildren();
    const link = document.createElement('a');
    link.href = 'docs/reproduction.md';
    link.textContent = 'Read the reproduction study.';
    note.append(p.description + ' ', link);
    $('preset').value = p.name;
    const { scenario, errors } = this.scenario();
    this.errors = errors;
    this.controls.show(this.texts(), errors);
    this.writeUrl();
    clearTimeout(this.timer);
    if (!scenario) {
      this.runner.cancel();
      document.body.dataset.state = 'invalid';
      $('progress').hidden = true;
      this.note(`Not run: ${Object.values(errors).join('; ')}`);
      return;
    }
    this.timer = setTimeout(() => this.run(scenario), immediate ? 0 : DEBOUNCE_MS);
  }

  async run(scenario) {
    const schemes = this.schemes.filter((s) => this.state.schemes.includes(s.name));
    const started = this.changedAt;
    const runStart = performance.now();
    this.charts?.free();
    this.charts = new Charts(scenario);
    this.scenarioUsed = scenario;
    this.results = new Map();
    this.statuses(schemes);
    const inputsKey = (s) => JSON.stringify(s.inputs.map((group) => scenario[group]));
    const keys = new Map(schemes.map((s) => [s.name, inputsKey(s)]));
    const reused = schemes.filter((s) => this.reusable.get(s.name)?.key === keys.get(s.name));
    for (const s of reused) this.accept(s.name, this.reusable.get(s.name).data);
    const fresh = schemes.filter((s) => !reused.includes(s));
    document.body.dataset.state = 'running';
    const progress = new Map();
    const bar = $('progress');
    bar.hidden = fresh.length === 0;
    bar.value = 0;
    this.note(`Simulating ${fresh.length} scheme(s)…`);
    const outcome = await this.runner.run(scenario, fresh.map((s) => s.name), {
      onProgress: (scheme, f) => {
        progress.set(scheme, f);
        bar.value = [...progress.values()].reduce((a, b) => a + b, 0) / fresh.length;
        this.statusOf(scheme, `running… ${Math.round(f * 100)} %`);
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
    this.runs += 1;
    window.__els = {
      runs: this.runs,
      totalMs: drawn - started,
      debounceMs: runStart - started,
      simulateMs: simulated - runStart,
      drawMs: drawn - simulated,
      schemeMs: Object.fromEntries(fresh.filter((s) => this.results.has(s.name)).map((s) => [s.name, this.results.get(s.name).ms])),
      reused: reused.map((s) => s.name),
    };
    const unchanged = reused.length ? `, ${reused.length} unchanged one(s) reused` : '';
    this.note(`${fresh.length} scheme(s) simulated${unchanged} and drawn in ${Math.round(drawn - started)} ms.`);
    document.body.dataset.state = 'done';
  }

  /** Takes the finished run `data` of `scheme` into the results and charts. */
  accept(scheme, data) {
    this.results.set(scheme, data);
    this.charts.setRun(scheme, data.columns);
    const m = data.metrics;
    this.statusOf(scheme, m.status === 'ok' ? `ran to t = ${m.t_end} s` : m.message, m.status);
  }

  scheduleDraw() {
    if (this.drawPending) return;
    this.drawPending = true;
    requestAnimationFrame(() => {
      this.drawPending = false;
      if (document.body.dataset.state === 'running') this.draw();
    });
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
    return this.schemes.filter((s) => this.results.has(s.name));
  }

  draw() {
    if (!this.charts) return;
    const shown = this.enabledWithResults();
    const names = shown.map((s) => s.name);
    const signals = this.state.embed && this.state.plots ? this.state.plots.filter((p) => this.signals.includes(p)) : this.signals;
    this.plots.render(this.charts, { signals, schemes: names, view: this.state.view, window: this.timeWindow() });
    this.plotWidth = $('plots').clientWidth;
    renderMetrics($('metrics'), shown, this.results);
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
      item.textContent = s.label;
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

  onResize() {
    const width = $('plots').clientWidth;
    if (this.results.size && Math.abs(width - (this.plotWidth ?? width)) > 40) {
      clearTimeout(this.resizeTimer);
      this.resizeTimer = setTimeout(() => this.draw(), 150);
    }
  }

  buildExports(shown) {
    const box = $('exports');
    box.replaceChildren();
    for (const s of shown) {
      const b = document.createElement('button');
      b.type = 'button';
      b.textContent = `${s.name}.csv`;
      b.dataset.export = `csv-${s.name}`;
      b.setAttribute('aria-label', `Download the ${s.label} trace as CSV`);
      b.addEventListener('click', () => download(new Blob([this.charts.csv(s.name)], { type: 'text/csv' }), `${s.name}.csv`));
      box.append(b);
    }
    const j = document.createElement('button');
    j.type = 'button';
    j.textContent = 'scenario + metrics.json';
    j.dataset.export = 'json';
    j.addEventListener('click', () => {
      const metrics = Object.fromEntries(shown.map((s) => [s.name, this.results.get(s.name).metrics]));
      const body = JSON.stringify({ scenario: this.scenarioUsed, metrics }, null, 2);
      download(new Blob([body], { type: 'application/json' }), 'els-run.json');
    });
    box.append(j);
  }

  buildArmControls() {
    const scrub = $('scrubber');
    scrub.addEventListener('input', () => {
      this.playing = false;
      $('play').textContent = 'Play';
      this.moveCursor((Number(scrub.value) / 1000) * (this.tEnd || 0));
    });
    $('play').addEventListener('click', () => {
      this.playing = !this.playing;
      $('play').textContent = this.playing ? 'Pause' : 'Play';
      if (this.playing) {
        if (this.cursor >= this.tEnd) this.cursor = 0;
        let last = performance.now();
        const tick = (now) => {
          if (!this.playing) return;
          const speed = Number($('speed').value);
          this.moveCursor(Math.min(this.tEnd, this.cursor + ((now - last) / 1000) * speed));
          last = now;
          if (this.cursor >= this.tEnd) {
            this.playing = false;
            $('play').textContent = 'Play';
            return;
          }
          requestAnimationFrame(tick);
        };
        requestAnimationFrame(tick);
      }
    });
  }

  moveCursor(t) {
    this.cursor = t;
    $('cursor-time').textContent = `t = ${t.toFixed(2)} s`;
    if (this.tEnd > 0) $('scrubber').value = String(Math.round((t / this.tEnd) * 1000));
    this.plots.setCursor(t);
    const runs = this.enabledWithResults().map((s) => ({ color: s.color, columns: this.results.get(s.name).columns }));
    this.views[this.plant.name].draw(t, runs, this.scenarioUsed.plant);
  }
}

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
