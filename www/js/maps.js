// The map view: one scheme over a grid of one or two numeric fields, each cell run
// in the explorer's worker pool and coloured by the chosen outcome. Cells run
// coarse to fine (two points of each axis first, then four, eight, …) and a cell
// not yet run is drawn faded with the value of the finished cell that stands for it,
// so a picture appears at once and sharpens, and a stopped map does not look
// finished (the legend counts the cells not run). The chart, grid.csv and the words are the
// module's, as `els sweep` writes them; hovering a cell reads it, clicking it loads
// its scenario into the main view (Back returns). A map is a `MapJob` handle that
// holds its definition and the cells finished so far; the form's fields, limits,
// menus and default are the modules' (the explorer's `mapAxes`, `forms().map`).
import { forms } from '../pkg/els_playground.js';
import { MapJob, mapAxes } from '../pkg/els_explorer.js';
import { $ } from './dom.js';
import { download } from './plots.js';
import { readNumber, writeDefinition, readDefinition, button } from './explorer.js';
import { fieldText } from './controls.js';
const HINT = 'Hover a cell to read it and click it to load its scenario above; or focus the map and use the arrow keys and Enter.';
const HEIGHT = 460;
const MIN_WIDTH = 600;
/** Redraws of the map while it fills, at most every this many ms. */
const REDRAW_MS = 250;

export class MapPanel {
  /** Runs maps around the scenario of `session` in `pool` (a PanelPool) and keeps
   *  the definition in the state of `model`; a clicked cell is loaded into `model`
   *  and run by `session`. */
  constructor(model, session, pool) {
    this.model = model;
    this.session = session;
    this.pool = pool;
    this.form = forms().map;
  }

  build() {
    for (const axis of ['x', 'y']) {
      $(`map-${axis}-field`).addEventListener('change', () => this.defaultAxisRange(axis));
    }
    $('map-run').addEventListener('click', () => this.run());
    $('map-stop').addEventListener('click', () => this.pool.cancel());
    $('map-form').addEventListener('input', () => {
      $('map-error').textContent = '';
    });
    for (const o of this.form.outcomes) $('map-metric').add(new Option(o.label, o.name));
    this.fillChoices();
  }

  /** After the reader picked another plant: the map of the last one is forgotten. */
  plantChanged() {
    this.model.state.map = null;
    this.fillChoices();
  }

  /** The field and scheme choices of the current plant, and the form from the link
   *  or the module's default map. */
  fillChoices() {
    const scenario = this.currentScenario();
    // In an embed the menus list only what the student may change.
    const all = mapAxes(scenario);
    this.withheld = new Set(all.map((a) => a.value));
    const allowed = all.filter((a) => this.model.mayChange(a.sets, 'student'));
    this.axes = new Map(allowed.map((a) => [a.value, a]));
    for (const a of allowed) this.withheld.delete(a.value);
    for (const axis of ['x', 'y']) {
      const select = $(`map-${axis}-field`);
      select.replaceChildren();
      if (axis === 'y') select.add(new Option('none (a line over the first field)', ''));
      for (const a of this.axes.values()) select.add(new Option(a.label, a.value));
    }
    $('map-scheme').replaceChildren(...this.model.schemes.map((s) => new Option(s.label, s.name)));
    const parts = readDefinition(this.model.state.map);
    const refused = this.refused(parts);
    if (refused.length) {
      // A link's map over a field the student may not change is not run.
      $('map-error').textContent = `${refused.join(' and ')}: set by the course page, so this map cannot vary it; choose a field the menus offer.`;
      this.model.state.map = null;
    }
    // The module's default map, without the fields not offered here.
    const fallback = this.form.default.filter(([k, v]) => k !== 'vary' || this.axes.has(v.split('=')[0]));
    if (!fallback.some(([k]) => k === 'vary') && this.axes.size) fallback.unshift(['vary', this.axes.keys().next().value]);
    this.fillForm(parts.length && !refused.length ? parts : fallback);
  }

  /** The fields a definition's `parts` vary that the menus withhold in an embed, by label. */
  refused(parts) {
    return parts
      .filter(([k]) => k === 'vary')
      .map(([, v]) => (v.includes('=') ? v.slice(0, v.indexOf('=')) : v))
      .filter((path) => this.withheld.has(path))
      .map((path) => this.model.fieldByPath.get(path.replace(/\[\d+\]$/, ''))?.label ?? path);
  }

  fillForm(parts) {
    const vary = parts.filter(([k]) => k === 'vary').map(([, v]) => v);
    ['x', 'y'].forEach((axis, i) => {
      const spec = vary[i];
      if (spec === undefined) {
        if (axis === 'y') $('map-y-field').value = '';
        return;
      }
      const at = spec.indexOf('=');
      $(`map-${axis}-field`).value = at < 0 ? spec : spec.slice(0, at);
      if (at < 0) return this.defaultAxisRange(axis);
      const [from, to, n, log] = spec.slice(at + 1).split(':');
      Object.assign($(`map-${axis}-from`), { value: from ?? '' });
      Object.assign($(`map-${axis}-to`), { value: to ?? '' });
      Object.assign($(`map-${axis}-n`), { value: n ?? '16' });
      $(`map-${axis}-log`).checked = log === 'log';
    });
    for (const [k, v] of parts) {
      if (k === 'scheme' && this.model.schemes.some((s) => s.name === v)) $('map-scheme').value = v;
      if (k === 'metric' && this.form.outcomes.some((o) => o.name === v)) $('map-metric').value = v;
      if (k === 'seeds') $('map-seeds').value = v;
    }
  }

  /** The main view's scenario, or the preset's while another plant has just been
   *  chosen and not yet run. */
  currentScenario() {
    const used = this.session.scenarioUsed;
    return used?.plant?.model === this.model.plant.name ? used : this.model.preset().scenario;
  }

  /** The range a newly chosen field starts from, around its current value, as the
   *  module gives it. */
  defaultAxisRange(axis) {
    const value = $(`map-${axis}-field`).value;
    if (!this.axes.has(value)) return;
    const choice = mapAxes(this.currentScenario()).find((a) => a.value === value);
    $(`map-${axis}-from`).value = choice.from;
    $(`map-${axis}-to`).value = choice.to;
    $(`map-${axis}-n`).value = String(choice.points);
    $(`map-${axis}-log`).checked = choice.log;
  }

  /** The form as { definition, text }, or { error } naming the field at fault. */
  readForm() {
    const vary = [];
    for (const axis of ['x', 'y']) {
      const path = $(`map-${axis}-field`).value;
      if (!path) continue;
      const which = axis === 'x' ? 'First field' : 'Second field';
      const label = $(`map-${axis}-field`).selectedOptions[0].textContent;
      const n = readNumber($(`map-${axis}-n`).value, `${which} (${label}): ${this.form.points.label}`, this.form.points);
      if (n.error) return { error: n.error };
      for (const end of ['from', 'to']) {
        if (!Number.isFinite(Number($(`map-${axis}-${end}`).value.trim() || NaN))) {
          return { error: `${which} (${label}): "${$(`map-${axis}-${end}`).value}" is not a number` };
        }
      }
      const from = $(`map-${axis}-from`).value.trim();
      const to = $(`map-${axis}-to`).value.trim();
      vary.push({ spec: `${path}=${from}:${to}:${n.value}${$(`map-${axis}-log`).checked ? ':log' : ''}`, which, label });
    }
    if (!vary.length) return { error: 'First field: choose a field to vary' };
    const seeds = readNumber($('map-seeds').value, this.form.seeds.label, this.form.seeds);
    if (seeds.error) return { error: seeds.error };
    const definition = { vary: vary.map((v) => v.spec), scheme: $('map-scheme').value, metric: $('map-metric').value, seeds: seeds.value };
    const parts = [...definition.vary.map((v) => ['vary', v]), ['scheme', definition.scheme], ['metric', definition.metric], ['seeds', definition.seeds]];
    return { definition, vary, text: writeDefinition(parts) };
  }

  async run() {
    const scenario = this.session.scenarioUsed;
    if (!scenario) {
      $('map-state').textContent = 'Wait for the simulator to start.';
      return;
    }
    const form = this.readForm();
    let job;
    try {
      if (form.error) throw new Error(form.error);
      job = new MapJob(scenario, form.definition);
    } catch (err) {
      // The module names the part: map.vary1 is the first field, map.vary2 the second.
      const part = String(err.field ?? '');
      const which = { 'map.vary1': form.vary?.[0], 'map.vary2': form.vary?.[1] }[part];
      const message = String(err.message ?? err).replace(/^map\.\w+: /, '');
      $('map-error').textContent = which ? `${which.which} (${which.label}): ${message}` : message;
      return;
    }
    this.model.state.map = form.text;
    this.model.writeUrl();
    this.map?.job.free();
    const map = {
      job,
      cells: job.cells,
      levels: job.levels(),
      base: { plant: this.model.plant.name, preset: this.model.state.preset, overrides: { ...this.model.state.overrides } },
      pictures: [],
      failures: [],
      started: performance.now(),
    };
    this.map = map;
    $('map-section').dataset.state = 'running';
    $('map-stop').disabled = false;
    const bar = $('map-progress');
    bar.hidden = false;
    bar.value = 0;
    $('map-readout').textContent = HINT;
    $('map-state').textContent = `Running ${map.cells} cells, coarse to fine…`;
    this.draw();
    const outcome = await this.pool.runner().run(scenario, [...job.order()].map((c) => ({ c, scheme: form.definition.scheme })), {
      onProgress: () => {},
      onResult: (_, data) => this.takeCell(map, data),
    }, { type: 'cell', definition: form.definition });
    if (this.map !== map) return;
    $('map-stop').disabled = true;
    bar.hidden = true;
    map.ms = performance.now() - map.started;
    window.__elsMap = { cells: job.finished, notRun: job.notRun, ms: map.ms, firstCell: map.firstCell ?? null, pictures: map.pictures };
    const seconds = (map.ms / 1000).toFixed(1);
    const refused = job.notAllowed;
    const notAllowed = refused ? `; ${refused} cell(s) are not allowed (hatched grey: hover one for why)` : '';
    $('map-state').textContent = outcome.cancelled
      ? `Stopped: ${job.finished} of ${map.cells} cells finished and kept, the ${job.notRun} not run drawn faded (${seconds} s)${notAllowed}.`
      : `Done: ${map.cells} cells in ${seconds} s${notAllowed}.`;
    $('map-section').dataset.state = outcome.cancelled ? 'stopped' : 'done';
    this.draw();
  }

  takeCell(map, data) {
    if (this.map !== map) return;
    if (data.type === 'failed') map.failures.push(`cell ${data.c}: ${data.message}`);
    else map.job.add(data.cell);
    const done = map.job.finished + map.failures.length;
    $('map-progress').value = done / map.cells;
    const now = performance.now();
    // Each full picture (a lattice of coarse_to_fine) is drawn the moment its last
    // cell arrives.
    const picture = map.levels.includes(done);
    const wait = Math.max(REDRAW_MS, 4 * (map.drawCost ?? 0));
    if (picture || done === 1 || now - (map.drawn ?? 0) >= wait) {
      $('map-state').textContent = `${done} of ${map.cells} cells…`;
      this.draw();
      map.drawn = performance.now();
      map.drawCost = map.drawn - now;
      if (done === 1) map.firstCell = map.drawn - map.started;
      if (picture) map.pictures.push({ cells: done, ms: map.drawn - map.started });
    }
  }

  /** Draws the map as far as it has got, with its exports. */
  draw() {
    const map = this.map;
    if (!map) return;
    const frame = $('map-result');
    // Narrower than 600 px the colour bar and the title would crowd the cells: a
    // phone scrolls the map sideways instead.
    const width = Math.max(MIN_WIDTH, Math.min(900, frame.clientWidth || 900));
    const theme = matchMedia('(prefers-color-scheme: dark)').matches ? 'dark' : 'light';
    let drawn;
    try {
      drawn = map.job.draw(width, HEIGHT, theme);
    } catch (err) {
      $('map-error').textContent = `The map could not be drawn: ${err.message ?? err}`;
      return;
    }
    const blob = new Blob([drawn.svg], { type: 'image/svg+xml' });
    let img = $('map-image');
    if (!img) {
      img = document.createElement('img');
      img.id = 'map-image';
      img.className = 'map-chart';
      img.tabIndex = 0;
      img.addEventListener('mousemove', (e) => this.readCell(this.cellAt(e)));
      img.addEventListener('click', (e) => this.loadCell(this.cellAt(e)));
      img.addEventListener('mouseleave', () => this.markCell(null));
      img.addEventListener('keydown', (e) => this.onKey(e));
      frame.querySelector('.map-frame').append(img);
    }
    if (img.src) URL.revokeObjectURL(img.src);
    img.src = URL.createObjectURL(blob);
    img.width = width;
    img.height = HEIGHT;
    img.alt = drawn.description;
    // Where the cells lie in the image's pixels, for the pointer (and for tests).
    img.dataset.edges = JSON.stringify(map.job.edges());
    const files = $('map-files');
    files.replaceChildren(
      button('grid.csv', () => download(new Blob([map.job.csv()], { type: 'text/csv' }), 'grid.csv'), 'One line per finished cell, as els sweep writes it'),
      ' ',
      button('heatmap.svg', () => download(blob, 'heatmap.svg'), 'The map as drawn'),
    );
  }

  /** Outlines cell `c` (null: none) over the map image. */
  markCell(c) {
    const map = this.map;
    const img = $('map-image');
    let mark = $('map-cursor');
    if (!mark) {
      mark = document.createElement('div');
      mark.id = 'map-cursor';
      mark.className = 'map-cursor';
      img.after(mark);
    }
    map.chosen = c ?? map.chosen;
    mark.hidden = c === null;
    if (c === null) return;
    const [x0, y0, x1, y1] = map.job.cellBox(c, img.height);
    const scale = img.getBoundingClientRect().width / img.width;
    Object.assign(mark.style, {
      left: `${img.offsetLeft + x0 * scale}px`,
      top: `${img.offsetTop + y0 * scale}px`,
      width: `${(x1 - x0) * scale}px`,
      height: `${(y1 - y0) * scale}px`,
    });
  }

  /** The cell under the pointer of event `e`, or null. */
  cellAt(e) {
    if (!this.map) return null;
    const box = e.target.getBoundingClientRect();
    const x = ((e.clientX - box.left) * e.target.width) / box.width;
    const y = ((e.clientY - box.top) * e.target.height) / box.height;
    return this.map.job.cellAt(x, y) ?? null;
  }

  /** Keys on the map: the arrows move the chosen cell, Enter loads it. */
  onKey(e) {
    const map = this.map;
    if (e.key === 'Enter' || e.key === ' ') {
      e.preventDefault();
      this.loadCell(map.chosen ?? 0);
      return;
    }
    const moves = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, 1], ArrowDown: [0, -1] };
    if (!moves[e.key]) return;
    e.preventDefault();
    // The first arrow picks the first cell; the next ones move from it.
    this.readCell(map.chosen === undefined ? 0 : map.job.step(map.chosen, ...moves[e.key]));
  }

  /** Says what cell `c` holds (null: none) and marks it on the map. */
  readCell(c) {
    this.markCell(c);
    $('map-readout').textContent = c === null ? HINT : this.map.job.readout(c);
  }

  /** Loads the scenario of the clicked cell into the main view: the map's base with
   *  the cell's values (a new history entry, so Back returns). */
  loadCell(c) {
    const map = this.map;
    if (c === null) return;
    if (map.base.plant !== this.model.plant.name) {
      $('map-readout').textContent = 'This map is of another plant: switch the plant back to load its cells.';
      return;
    }
    const overrides = { ...map.base.overrides };
    for (const { path, value } of map.job.cellFields(c)) {
      overrides[path] = fieldText(this.model.fieldByPath.get(path), value);
    }
    // What the student may not change keeps its value (the model decides).
    const kept = this.model.load(map.base.preset, overrides);
    this.session.refresh();
    const paths = map.job.axes().map((a) => a.path);
    const held = kept.length ? ` ${this.model.keptText(kept)}` : '';
    $('map-readout').textContent = `Loaded ${paths.join(' and ')} of that cell into the view above (Back returns).${held}`;
    $('plots').scrollIntoView({ block: 'start' });
  }
}
