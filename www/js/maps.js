// The map view: one scheme over a grid of one or two numeric fields, each cell run
// in the explorer's worker pool and coloured by the chosen outcome. Cells run
// coarse to fine (two points of each axis first, then four, eight, …) and a cell
// not yet run is drawn with the value of the finished cell that stands for it, so a
// picture appears at once and sharpens. The chart, grid.csv and the words are the
// module's, as `els sweep` writes them; hovering a cell reads it, clicking it loads
// its scenario into the main view (Back returns).
import { checkMap, mapSvg, mapCellFields } from '../pkg/els_playground.js';
import { $ } from './dom.js';
import { download } from './plots.js';
import { readNumber, writeDefinition, readDefinition, button } from './explorer.js';
import { fieldText } from './controls.js';
import { getPath } from './state.js';

const METRICS = [
  ['status', 'ran to the end or stopped'],
  ['stop_time', 'time the run ended'],
  ['iae', 'IAE (sum over the DOFs)'],
  ['miac', 'MIAC (sum over the DOFs)'],
  ['max_e1', 'largest |e1|'],
  ['margin', 'smallest margin to κ_c'],
  ['chattering', 'chattering (sum over the DOFs)'],
];
const MAX_SEEDS = 100;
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
    for (const [name, text] of METRICS) $('map-metric').add(new Option(text, name));
    this.fillChoices();
  }

  /** After the reader picked another plant: the map of the last one is forgotten. */
  plantChanged() {
    this.model.state.map = null;
    this.fillChoices();
  }

  /** The field and scheme choices of the current plant, and the form from the link
   *  or the defaults: q0 of the first DOF against the direct scheme's gain k. */
  fillChoices() {
    const numeric = this.model.fields.filter((f) => f.kind === 'number' || f.kind === 'integer');
    for (const axis of ['x', 'y']) {
      const select = $(`map-${axis}-field`);
      select.replaceChildren();
      if (axis === 'y') select.add(new Option('none (a line over the first field)', ''));
      // Derived: q0 set so that the largest initial error is this share of its bound.
      select.add(new Option('initial error as a share of its bound (e0/kappa)', 'e0/kappa'));
      for (const f of numeric) {
        if (!f.per_joint) {
          select.add(new Option(f.label, f.path));
          continue;
        }
        this.model.plant.dofs.forEach((d, i) => select.add(new Option(`${f.label}, ${d.name}`, `${f.path}[${i}]`)));
        select.add(new Option(`${f.label}, every ${this.model.plant.dofs.length > 1 ? 'DOF' : 'one'}`, f.path));
      }
    }
    $('map-scheme').replaceChildren(...this.model.schemes.map((s) => new Option(s.label, s.name)));
    const parts = readDefinition(this.model.state.map);
    if (parts.length) this.fillForm(parts);
    else this.fillForm([['vary', 'task.q0[0]'], ['vary', 'direct.k'], ['scheme', 'direct'], ['metric', 'status'], ['seeds', '1']]);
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
      if (k === 'metric' && METRICS.some(([m]) => m === v)) $('map-metric').value = v;
      if (k === 'seeds') $('map-seeds').value = v;
    }
  }

  /** A field's range around its current value: a quarter to four times it (log
   *  spaced) when positive, ±1 around it otherwise. */
  defaultAxisRange(axis) {
    const choice = $(`map-${axis}-field`).value;
    if (!choice) return;
    if (choice === 'e0/kappa') {
      Object.assign($(`map-${axis}-from`), { value: '0.05' });
      Object.assign($(`map-${axis}-to`), { value: '0.95' });
      $(`map-${axis}-n`).value = '16';
      $(`map-${axis}-log`).checked = false;
      return;
    }
    const value = this.currentValue(choice);
    const positive = value > 0;
    const round = (v) => String(Number(v.toPrecision(3)));
    $(`map-${axis}-from`).value = round(positive ? value / 4 : value - 1);
    $(`map-${axis}-to`).value = round(positive ? value * 4 : value + 1);
    $(`map-${axis}-n`).value = '16';
    $(`map-${axis}-log`).checked = positive;
  }

  /** The current value of `path` or `path[i]` in the main view's scenario. */
  currentValue(choice) {
    const [, path, index] = choice.match(/^([^[]+)(?:\[(\d+)\])?$/);
    const v = getPath(this.session.scenarioUsed ?? this.model.preset().scenario, path);
    return Array.isArray(v) ? v[Number(index ?? 0)] : v;
  }

  /** The form as { definition, text }, or { error } naming the field at fault. */
  readForm() {
    const vary = [];
    for (const axis of ['x', 'y']) {
      const path = $(`map-${axis}-field`).value;
      if (!path) continue;
      const which = axis === 'x' ? 'First field' : 'Second field';
      const label = $(`map-${axis}-field`).selectedOptions[0].textContent;
      const n = readNumber($(`map-${axis}-n`).value, `${which} (${label}): points`, { min: 2, max: 256, integer: true });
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
    const seeds = readNumber($('map-seeds').value, 'Seeds per cell', { min: 1, max: MAX_SEEDS, integer: true });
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
    let info;
    try {
      if (form.error) throw new Error(form.error);
      info = checkMap(scenario, form.definition);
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
    const map = {
      scenario,
      definition: form.definition,
      info,
      base: { plant: this.model.plant.name, preset: this.model.state.preset, overrides: { ...this.model.state.overrides } },
      cells: new Map(),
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
    $('map-state').textContent = `Running ${info.cells} cells, coarse to fine…`;
    this.draw();
    const outcome = await this.pool.runner().run(scenario, info.order.map((c) => ({ c, scheme: form.definition.scheme })), {
      onProgress: () => {},
      onResult: (_, data) => this.takeCell(map, data),
    }, { type: 'cell', definition: form.definition });
    if (this.map !== map) return;
    $('map-stop').disabled = true;
    bar.hidden = true;
    map.ms = performance.now() - map.started;
    window.__elsMap = { cells: map.cells.size, ms: map.ms, firstCell: map.firstCell ?? null, pictures: map.pictures };
    const seconds = (map.ms / 1000).toFixed(1);
    const refused = [...map.cells.values()].filter((c) => c.not_allowed).length;
    const notAllowed = refused ? `; ${refused} cell(s) are not allowed (hatched grey: hover one for why)` : '';
    $('map-state').textContent = outcome.cancelled
      ? `Stopped: ${map.cells.size} of ${info.cells} cells finished and kept (${seconds} s)${notAllowed}.`
      : `Done: ${info.cells} cells in ${seconds} s${notAllowed}.`;
    $('map-section').dataset.state = outcome.cancelled ? 'stopped' : 'done';
    this.draw();
  }

  takeCell(map, data) {
    if (this.map !== map) return;
    if (data.type === 'failed') map.failures.push(`cell ${data.c}: ${data.message}`);
    else map.cells.set(data.c, data.cell);
    const done = map.cells.size + map.failures.length;
    $('map-progress').value = done / map.info.cells;
    const now = performance.now();
    // Each full picture (a lattice of coarse_to_fine) is drawn the moment its last
    // cell arrives.
    const picture = map.info.levels.includes(done);
    const wait = Math.max(REDRAW_MS, 4 * (map.drawCost ?? 0));
    if (picture || done === 1 || now - (map.drawn ?? 0) >= wait) {
      $('map-state').textContent = `${done} of ${map.info.cells} cells…`;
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
      drawn = mapSvg(map.scenario, map.definition, [...map.cells.values()], width, HEIGHT, theme);
    } catch (err) {
      $('map-error').textContent = `The map could not be drawn: ${err.message ?? err}`;
      return;
    }
    map.drawnMap = drawn;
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
    img.dataset.edges = JSON.stringify({ x: drawn.x_edges, y: drawn.y_edges });
    const files = $('map-files');
    files.replaceChildren(
      button('grid.csv', () => download(new Blob([drawn.csv], { type: 'text/csv' }), 'grid.csv'), 'One line per finished cell, as els sweep writes it'),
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
    const ny = map.info.shape[1];
    const { x_edges: xs, y_edges: ys } = map.drawnMap;
    const scale = img.getBoundingClientRect().width / img.width;
    const i = Math.floor(c / ny);
    const j = c % ny;
    const [x0, x1] = [xs[i], xs[i + 1]].sort((a, b) => a - b);
    const [y0, y1] = ys.length ? [ys[j], ys[j + 1]].sort((a, b) => a - b) : [0, img.height];
    Object.assign(mark.style, {
      left: `${img.offsetLeft + x0 * scale}px`,
      top: `${img.offsetTop + y0 * scale}px`,
      width: `${(x1 - x0) * scale}px`,
      height: `${(y1 - y0) * scale}px`,
    });
  }

  /** The cell under the pointer of event `e`, or null. */
  cellAt(e) {
    const map = this.map;
    const geometry = map?.drawnMap;
    if (!geometry) return null;
    const box = e.target.getBoundingClientRect();
    const x = ((e.clientX - box.left) * e.target.width) / box.width;
    const y = ((e.clientY - box.top) * e.target.height) / box.height;
    const find = (edges, v) => {
      for (let i = 0; i + 1 < edges.length; i++) {
        const [a, b] = [edges[i], edges[i + 1]].sort((p, q) => p - q);
        if (v >= a && v < b) return i;
      }
      return -1;
    };
    const i = find(geometry.x_edges, x);
    if (i < 0) return null;
    const [nx, ny] = map.info.shape;
    const j = ny === 1 ? 0 : find(geometry.y_edges, y);
    if (j < 0 || i >= nx) return null;
    return i * ny + j;
  }

  /** Keys on the map: the arrows move the chosen cell, Enter loads it. */
  onKey(e) {
    const map = this.map;
    const [nx, ny] = map.info.shape;
    const c = map.chosen ?? 0;
    let [i, j] = [Math.floor(c / ny), c % ny];
    if (e.key === 'Enter' || e.key === ' ') {
      e.preventDefault();
      this.loadCell(c);
      return;
    }
    const moves = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, 1], ArrowDown: [0, -1] };
    if (!moves[e.key]) return;
    e.preventDefault();
    if (map.chosen !== undefined) {
      i = Math.min(nx - 1, Math.max(0, i + moves[e.key][0]));
      j = Math.min(ny - 1, Math.max(0, j + moves[e.key][1]));
    }
    this.readCell(i * ny + j);
  }

  /** Says what cell `c` holds (null: none) and marks it on the map. */
  readCell(c) {
    const map = this.map;
    this.markCell(c);
    const out = $('map-readout');
    if (c === null) {
      out.textContent = HINT;
      return;
    }
    const ny = map.info.shape[1];
    const point = map.info.axes.map((a, k) => `${a.path} = ${fmt(a.values[k === 0 ? Math.floor(c / ny) : c % ny])}`).join(', ');
    const cell = map.cells.get(c);
    if (!cell) {
      out.textContent = `${point}: not run yet (shown with the value of a coarser cell).`;
      return;
    }
    if (cell.not_allowed) {
      out.textContent = `${point}: not allowed, so not run: ${cell.why}`;
      return;
    }
    const seeds = map.definition.seeds;
    const ran = seeds === 1 ? (cell.ran === 1 ? 'ran to the end' : `stopped at ${fmt(cell.t_end)} s`) : `${Math.round(cell.ran * 100)} % of ${seeds} seeds ran to the end, median end ${fmt(cell.t_end)} s`;
    const metric = ['status', 'stop_time'].includes(map.definition.metric) ? '' : `; ${map.info.metric} ${fmt(cell.metric)}`;
    out.textContent = `${point}: ${ran}${metric}. Click (or Enter) to load it.`;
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
    for (const { path, value } of mapCellFields(map.scenario, map.definition, c)) {
      overrides[path] = fieldText(this.model.fieldByPath.get(path), value);
    }
    this.model.load(map.base.preset, overrides);
    this.session.refresh();
    $('map-readout').textContent = `Loaded ${map.info.axes.map((a) => a.path).join(' and ')} of that cell into the view above (Back returns).`;
    $('plots').scrollIntoView({ block: 'start' });
  }
}

function fmt(v) {
  return Number.isFinite(v) ? String(Number(v.toPrecision(4))) : String(v);
}
