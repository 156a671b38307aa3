// The view state and the scenario overrides, and their permalink form.
//
// A permalink holds the plant, the preset, the fields
// changed from it, the enabled schemes, the view and the pinned runs, as
// `#preset=kappa-c&schemes=direct,indirect&plant.m1=1.7&pin=direct.k%3D16`;
// `plant=vessel` alone opens the plant's first preset. A pin holds its own preset,
// schemes and changed fields in the same form, and is simulated again on load. An
// ensemble's and a map's definitions (`ensemble=seeds=20;plant=20%`,
// `map=vary=direct.k=4:64:16:log;scheme=direct;metric=status;seeds=1`) are kept,
// not their results: they run again on load.
// `lesson=NAME` opens the lesson lessons/NAME.json (NAME of a-z, 0-9 and -).
// Field values stay text here: they are validated like typed input by the
// controls, and never inserted as HTML.

export const SECTIONS = ['arm', 'metrics', 'status', 'rates', 'ensemble', 'map', 'claims'];
export const MAX_PINS = 6;
/** Longest value a link (and a typed field) may hold, in characters. */
export const MAX_PARAM = 200;
const MAX_PIN = 2000;
const MAX_PARAMS = 100;
/** Longest part of a value a message quotes, in characters. */
const QUOTED = 24;

/** `text`, or its start with an ellipsis when it is longer than a message quotes. */
export const excerpt = (text) => (text.length > QUOTED ? `${text.slice(0, QUOTED - 1)}…` : text);

/** What is wrong with a time window from `from` to `to` (texts of seconds; an empty
 *  start is 0, an empty end the run's), or null when it can be read. */
export function windowProblem(from, to) {
  const seconds = (t) => (t === '' ? null : Number(t));
  const a = seconds(from) ?? 0;
  const b = seconds(to);
  if (!Number.isFinite(a) || a < 0) return `the start "${excerpt(from)}" must be a number of seconds ≥ 0`;
  if (b !== null && !(Number.isFinite(b) && b > a)) return `the end "${excerpt(to)}" must be a number of seconds after the start`;
  return null;
}

/** Reads the parameters of the query and the hash (the hash wins), and the pins. */
function params(location) {
  const out = new Map();
  let pins = [];
  for (const source of [location.search.slice(1), location.hash.slice(1)]) {
    let entries;
    try {
      entries = new URLSearchParams(source);
    } catch {
      continue;
    }
    const here = entries.getAll('pin');
    if (here.length) pins = here.slice(0, MAX_PINS).map((v) => v.slice(0, MAX_PIN));
    for (const [k, v] of entries) {
      if (k === 'pin') continue;
      if (out.size >= MAX_PARAMS && !out.has(k)) break;
      out.set(k.slice(0, MAX_PARAM), v.slice(0, MAX_PARAM));
    }
  }
  return { values: out, pins };
}

/** A pin's permalink form: its preset, schemes and changed fields. */
export function writePin({ preset, schemes, overrides }) {
  const p = new URLSearchParams({ preset, schemes: schemes.join(',') });
  for (const [k, v] of Object.entries(overrides)) p.set(k, v);
  return p.toString();
}

/** A pin read from its permalink form, or null when it names no preset. Fields not
 *  in `fieldPaths` and schemes not in `schemeNames` are left out. */
export function readPin(text, { presetNames, schemeNames, fieldPaths }) {
  let p;
  try {
    p = new URLSearchParams(text);
  } catch {
    return null;
  }
  const preset = p.get('preset');
  if (!presetNames.includes(preset)) return null;
  const overrides = {};
  for (const [k, v] of p) if (fieldPaths.includes(k)) overrides[k] = v.slice(0, MAX_PARAM);
  return { preset, schemes: list(p.get('schemes') ?? '', schemeNames), overrides };
}

function list(value, allowed) {
  if (value === undefined) return null;
  return value.split(',').map((s) => s.trim()).filter((s) => allowed.includes(s));
}

/** The state of a page whose URL asks for nothing: `shownAtFirst` are the schemes
 *  it runs. */
export function blankState(shownAtFirst) {
  return {
    preset: null,
    plant: null,
    overrides: {},
    schemes: [...shownAtFirst],
    view: 'overlay',
    embed: false,
    window: null,
    plots: null,
    controls: null,
    scales: {},
    pins: [],
    origins: null,
    locked: null,
    ensemble: null,
    map: null,
    lesson: null,
    ignored: [],
  };
}

/**
 * The state a URL asks for. `fieldPaths`, `schemeNames`, `signalNames` and
 * `scaleNames` say what exists; `presetNames` which presets do; `shownAtFirst`
 * which schemes run unless the URL says. Unknown keys are reported in `ignored`.
 */
export function readState(location, { fieldPaths, schemeNames, presetNames, signalNames, plantNames, shownAtFirst, scaleNames }) {
  const { values: p, pins } = params(location);
  const state = blankState(shownAtFirst);
  const { ignored } = state;
  for (const text of pins) {
    const pin = readPin(text, { presetNames, schemeNames, fieldPaths });
    if (pin) state.pins.push(pin);
    else ignored.push(`pin=${text.slice(0, 40)}`);
  }
  for (const [key, value] of p) {
    if (key === 'preset') {
      if (presetNames.includes(value)) state.preset = value;
      else ignored.push(`preset=${value}`);
    } else if (key === 'plant') {
      if (plantNames.includes(value)) state.plant = value;
      else ignored.push(`plant=${value}`);
    } else if (key === 'schemes') {
      state.schemes = list(value, schemeNames);
    } else if (key === 'view') {
      state.view = value === 'side' ? 'side' : 'overlay';
    } else if (key === 'window') {
      state.window = value;
    } else if (key === 'embed') {
      state.embed = value === '1' || value === 'true';
    } else if (key === 'plots') {
      state.plots = list(value, [...signalNames, ...SECTIONS]);
    } else if (key === 'controls') {
      state.controls = list(value, ['schemes', ...fieldPaths]);
    } else if (key === 'locked') {
      state.locked = list(value, fieldPaths);
    } else if (key === 'origin') {
      // Origins a course page may send requests from, each exactly an origin.
      state.origins = value.split(',').map((o) => o.trim()).filter((o) => {
        try {
          return new URL(o).origin === o;
        } catch {
          return false;
        }
      });
      if (!state.origins.length) ignored.push(`origin=${value.slice(0, 40)}`);
    } else if (key === 'lesson') {
      if (/^[a-z0-9-]+$/.test(value)) state.lesson = value;
      else ignored.push(`lesson=${value.slice(0, 40)}`);
    } else if (key === 'ensemble' || key === 'map') {
      state[key] = value;
    } else if (key === 'scales') {
      for (const item of value.split(',')) {
        const [signal, scale] = item.split(':');
        if (signalNames.includes(signal) && scaleNames.includes(scale)) state.scales[signal] = scale;
      }
    } else if (fieldPaths.includes(key)) {
      state.overrides[key] = value;
    } else {
      ignored.push(key);
    }
  }
  return state;
}

/** The permalink hash of `state`. */
export function writeHash(state) {
  const p = new URLSearchParams();
  if (state.plant) p.set('plant', state.plant);
  p.set('preset', state.preset);
  p.set('schemes', state.schemes.join(','));
  if (state.view !== 'overlay') p.set('view', state.view);
  if (state.embed) p.set('embed', '1');
  if (state.window) p.set('window', state.window);
  if (state.plots) p.set('plots', state.plots.join(','));
  if (state.controls) p.set('controls', state.controls.join(','));
  if (state.locked) p.set('locked', state.locked.join(','));
  if (state.origins?.length) p.set('origin', state.origins.join(','));
  const scales = Object.entries(state.scales).map(([signal, scale]) => `${signal}:${scale}`);
  if (scales.length) p.set('scales', scales.join(','));
  if (state.ensemble) p.set('ensemble', state.ensemble);
  if (state.map) p.set('map', state.map);
  if (state.lesson) p.set('lesson', state.lesson);
  for (const [k, v] of Object.entries(state.overrides)) p.set(k, v);
  for (const pin of state.pins) p.append('pin', writePin(pin));
  return '#' + p.toString();
}

/** Sets `value` at the dotted `path` of the nested object `target`. */
export function setPath(target, path, value) {
  const keys = path.split('.');
  let node = target;
  for (const k of keys.slice(0, -1)) {
    if (typeof node[k] !== 'object' || node[k] === null) node[k] = {};
    node = node[k];
  }
  node[keys[keys.length - 1]] = value;
}

/** The value at the dotted `path` of `source`. */
export function getPath(source, path) {
  return path.split('.').reduce((node, k) => (node == null ? undefined : node[k]), source);
}
