// A saved state: the page's whole state as one versioned JSON object (the plant,
// the preset, the changed fields, the schemes, the view, the time window, the
// charts' scales, the pins, the ensemble's and the map's definitions and the
// lesson's progress), which the embed API's `get-state` returns and `set-state`
// restores, and which the page saves and loads as a file (and a course package
// keeps as its suspend data). It holds what a permalink holds and never an embed's
// own settings (embed=, plots=, controls=, locked=, origin=). Reading one checks
// every part of it by name, and a state with any problem is refused whole.
// Documented in docs/embedding.md.
import { MAX_PARAM, MAX_PINS, excerpt, windowProblem } from './state.js';

export const FORMAT = 'els-playground-state';
/** The version written; version 1 (before lessons) had no `lesson` key. */
export const VERSION = 2;
/** The keys of a saved state of each version read, in the order it is written. */
const KEYS_V1 = ['format', 'version', 'plant', 'preset', 'fields', 'schemes', 'view', 'window', 'scales', 'pins', 'ensemble', 'map'];
const KEYS_BY_VERSION = new Map([[1, KEYS_V1], [2, [...KEYS_V1, 'lesson']]]);
const LESSON_KEYS = ['name', 'step', 'answered', 'passed'];
const PIN_KEYS = ['preset', 'schemes', 'fields'];
const VIEWS = ['overlay', 'side'];
/** Largest file the page reads as a saved state, in bytes (one is a few kB). */
export const MAX_FILE_BYTES = 2 ** 20;
/** Most problems a refusal lists in words; the rest are counted. */
const LISTED = 10;

const isPlainObject = (v) => typeof v === 'object' && v !== null && [Object.prototype, null].includes(Object.getPrototypeOf(v));

/** `v` as a message names it: a string quoted (its start, if long), a list or an
 *  object by its kind. */
function shown(v) {
  if (v === undefined) return 'missing';
  if (typeof v === 'string') return JSON.stringify(excerpt(v));
  if (Array.isArray(v)) return 'a list';
  if (typeof v === 'object' && v !== null) return 'an object';
  return String(v);
}

/** The name of the plant each preset is of, as a function of the preset's name. */
const plantOfPreset = (byPlant) => (name) => [...byPlant].find(([, c]) => c.presetNames.includes(name))?.[0];

/**
 * The saved state of `model` (a ScenarioModel, or anything with its `state`,
 * `stateNames` and `lesson`): a plain JSON object whose keys, and the fields,
 * schemes and signals in it, come in a fixed order (the catalog's), so that one
 * state is always written as the same bytes. `lesson` is the shown lesson's
 * progress, { name, step, answered, passed } (steps counted from 0, the steps whose
 * question was answered right and whose check passed, ascending), or null.
 */
export function wholeState({ state, stateNames: names, lesson }) {
  const plantOf = plantOfPreset(names.byPlant);
  const inOrder = (order, values) => Object.fromEntries(order.filter((k) => Object.hasOwn(values, k)).map((k) => [k, values[k]]));
  const schemes = (list) => names.schemeNames.filter((n) => list.includes(n));
  const catalog = names.byPlant.get(state.plant);
  return {
    format: FORMAT,
    version: VERSION,
    plant: state.plant,
    preset: state.preset,
    fields: inOrder(catalog.fieldPaths, state.overrides),
    schemes: schemes(state.schemes),
    view: state.view,
    window: state.window,
    scales: inOrder(catalog.signalNames, state.scales),
    pins: state.pins.map((pin) => ({
      preset: pin.preset,
      schemes: schemes(pin.schemes),
      fields: inOrder(names.byPlant.get(plantOf(pin.preset)).fieldPaths, pin.overrides),
    })),
    ensemble: state.ensemble,
    map: state.map,
    lesson: lesson ? lesson.progress() : null,
  };
}

/**
 * Reads the saved state `value` against the catalog's `names` (a ScenarioModel's
 * `stateNames`) and the lesson the page shows (`shownLesson`: { name, steps }, each
 * step with its `question` and `check` or without them, or null): { state, lesson } with the
 * parts of a page's state it sets (`overrides` the changed fields as text, each pin
 * { preset, schemes, overrides }) and the lesson's progress (as wholeState writes
 * it, or null), or { errors } naming every part that is unknown, missing or not of
 * its form. The field values are text here: the scenario model validates them as
 * typed input.
 */
export function readWholeState(value, names, shownLesson = null) {
  const reads = [...KEYS_BY_VERSION.keys()].join(' and ');
  if (!isPlainObject(value)) return { errors: [`a saved state is a JSON object whose format is "${FORMAT}"; this is ${shown(value)}`] };
  if (value.format !== FORMAT) return { errors: [`format must be "${FORMAT}" (it is ${shown(value.format)})`] };
  if (!Object.hasOwn(value, 'version')) return { errors: [`version is missing: this page reads versions ${reads}`] };
  const keys = KEYS_BY_VERSION.get(value.version);
  if (!keys) return { errors: [`version ${shown(value.version)} is not known: this page reads versions ${reads}`] };
  const errors = [];
  for (const key of Object.keys(value)) if (!keys.includes(key)) errors.push(`unknown key ${shown(key)}`);
  for (const key of keys) if (!Object.hasOwn(value, key)) errors.push(`the key "${key}" is missing`);
  const plantOf = plantOfPreset(names.byPlant);

  const { plant } = value;
  const catalog = typeof plant === 'string' ? names.byPlant.get(plant) : undefined;
  if (plant !== undefined && !catalog) errors.push(`plant must be one of ${names.plantNames.join(', ')} (it is ${shown(plant)})`);
  const preset = readPreset(value.preset, 'preset', plant, catalog, names, errors);
  const state = {
    plant,
    preset,
    overrides: readFields(value.fields, 'fields', plant, catalog, names, errors),
    schemes: readSchemes(value.schemes, 'schemes', names, errors),
    view: value.view,
    window: value.window,
    scales: {},
    pins: [],
    ensemble: value.ensemble,
    map: value.map,
  };
  if (value.view !== undefined && !VIEWS.includes(value.view)) errors.push(`view must be "overlay" or "side" (it is ${shown(value.view)})`);
  readWindow(value.window, errors);
  const { scales } = value;
  if (scales !== undefined && !isPlainObject(scales)) errors.push(`scales must be an object of signals and their scales (${names.scaleNames.join(' or ')})`);
  else if (scales !== undefined) {
    for (const [signal, scale] of Object.entries(scales)) {
      if (catalog && !catalog.signalNames.includes(signal)) errors.push(`unknown signal ${shown(signal)} in scales (the ${plant} plant's: ${catalog.signalNames.join(', ')})`);
      else if (!names.scaleNames.includes(scale)) errors.push(`the scale of ${shown(signal)} must be one of ${names.scaleNames.join(', ')} (it is ${shown(scale)})`);
      else state.scales[signal] = scale;
    }
  }
  const { pins } = value;
  if (pins !== undefined && !Array.isArray(pins)) errors.push('pins must be a list of pins, each { "preset", "schemes", "fields" }');
  else if (pins?.length > MAX_PINS) errors.push(`pins: at most ${MAX_PINS} (there are ${pins.length})`);
  else {
    (pins ?? []).forEach((pin, i) => {
      const where = `pin ${i + 1}`;
      if (!isPlainObject(pin)) {
        errors.push(`${where} must be an object { "preset", "schemes", "fields" } (it is ${shown(pin)})`);
        return;
      }
      for (const key of Object.keys(pin)) if (!PIN_KEYS.includes(key)) errors.push(`${where}: unknown key ${shown(key)}`);
      for (const key of PIN_KEYS) if (!Object.hasOwn(pin, key)) errors.push(`${where}: the key "${key}" is missing`);
      const pinPreset = readPreset(pin.preset, `${where}: preset`, undefined, undefined, names, errors);
      const pinPlant = plantOf(pinPreset);
      state.pins.push({
        preset: pinPreset,
        schemes: readSchemes(pin.schemes, `${where}: schemes`, names, errors),
        overrides: readFields(pin.fields, `${where}: fields`, pinPlant, names.byPlant.get(pinPlant), names, errors),
      });
    });
  }
  for (const key of ['ensemble', 'map']) {
    const text = value[key];
    if (text === undefined || text === null) continue;
    if (typeof text !== 'string') errors.push(`${key} must be null or a definition's text, as a permalink's ${key}= holds it (it is ${shown(text)})`);
    else if (text.length > MAX_PARAM) errors.push(`${key} is longer than ${MAX_PARAM} characters`);
  }
  const lesson = readLesson(value.lesson ?? null, shownLesson, errors);
  return errors.length ? { errors } : { state, lesson };
}

/** The lesson's progress `progress` (null: none), checked against the lesson the
 *  page shows (`page`, as readWholeState takes it): its name, a step of it, and
 *  steps that have a question (`answered`) and a check (`passed`). */
function readLesson(progress, page, errors) {
  if (progress === null) return null;
  const form = 'lesson must be null or { "name", "step", "answered", "passed" }';
  if (!isPlainObject(progress)) {
    errors.push(`${form} (it is ${shown(progress)})`);
    return null;
  }
  const before = errors.length;
  for (const key of Object.keys(progress)) if (!LESSON_KEYS.includes(key)) errors.push(`lesson: unknown key ${shown(key)}`);
  for (const key of LESSON_KEYS) if (!Object.hasOwn(progress, key)) errors.push(`lesson: the key "${key}" is missing`);
  const { name, step, answered, passed } = progress;
  if (!page) errors.push(`lesson ${shown(name)}: this page shows no lesson (a lesson's progress is restored on its page, ?lesson=NAME)`);
  else if (name !== page.name) errors.push(`lesson ${shown(name)}: this page shows the lesson "${page.name}"`);
  if (errors.length > before) return null;
  const last = page.steps.length - 1;
  const isStep = (i) => Number.isInteger(i) && i >= 0 && i <= last;
  if (!isStep(step)) errors.push(`lesson: step must be a step of "${page.name}", from 0 to ${last} (it is ${shown(step)})`);
  const steps = (list, key, has) => {
    if (!Array.isArray(list) || !list.every(isStep) || new Set(list).size !== list.length) {
      errors.push(`lesson: ${key} must be a list of distinct steps from 0 to ${last} (it is ${shown(list)})`);
      return [];
    }
    for (const i of list) if (!page.steps[i][has]) errors.push(`lesson: ${key}: step ${i} has no ${has}`);
    return [...list].sort((a, b) => a - b);
  };
  const read = { name, step, answered: steps(answered, 'answered', 'question'), passed: steps(passed, 'passed', 'check') };
  return errors.length > before ? null : read;
}

/** The preset named by `name` (at `where`), which must be of `plant` when that is a
 *  known plant (`catalog`); null, with the problem in `errors`, when it is not. */
function readPreset(name, where, plant, catalog, names, errors) {
  if (name === undefined) return null;
  if (typeof name !== 'string' || !names.presetNames.includes(name)) {
    errors.push(`${where}: unknown preset ${shown(name)}`);
    return null;
  }
  if (catalog && !catalog.presetNames.includes(name)) {
    errors.push(`${where} ${shown(name)} is of the ${plantOfPreset(names.byPlant)(name)} plant, not of ${plant} (the ${plant} plant's presets: ${catalog.presetNames.join(', ')})`);
    return null;
  }
  return name;
}

/** The scheme names of the list `list` (at `where`), in the catalog's order. */
function readSchemes(list, where, names, errors) {
  if (list === undefined) return [];
  if (!Array.isArray(list) || list.some((s) => typeof s !== 'string')) {
    errors.push(`${where} must be a list of scheme names, such as ["direct", "smc"]`);
    return [];
  }
  for (const s of list) if (!names.schemeNames.includes(s)) errors.push(`${where}: unknown scheme ${shown(s)} (the schemes: ${names.schemeNames.join(', ')})`);
  return names.schemeNames.filter((n) => list.includes(n));
}

/** The changed fields `fields` (at `where`) of `plant` as text: each value a string,
 *  a number, true or false, or a list of numbers (one per degree of freedom). */
function readFields(fields, where, plant, catalog, names, errors) {
  const overrides = {};
  if (fields === undefined) return overrides;
  if (!isPlainObject(fields)) {
    errors.push(`${where} must be an object of field paths and values, such as { "direct.k": "5" }`);
    return overrides;
  }
  for (const [path, value] of Object.entries(fields)) {
    if (!names.fieldPaths.includes(path)) {
      errors.push(`${where}: unknown field ${shown(path)}`);
      continue;
    }
    if (catalog && !catalog.fieldPaths.includes(path)) {
      errors.push(`${where}: ${shown(path)} is not a field of the ${plant} plant`);
      continue;
    }
    const scalar = (v) => typeof v === 'string' || typeof v === 'boolean' || (typeof v === 'number' && Number.isFinite(v));
    const text = scalar(value) ? String(value) : Array.isArray(value) && value.length && value.every(scalar) ? value.map(String).join(',') : null;
    if (text === null) errors.push(`${where}: ${shown(path)} must be text, a number or a list of numbers (it is ${shown(value)})`);
    else if (text.length > MAX_PARAM) errors.push(`${where}: ${shown(path)} is longer than ${MAX_PARAM} characters`);
    else overrides[path] = text;
  }
  return overrides;
}

/** Checks the time window's text "from,to" (in seconds; an empty end is the run's). */
function readWindow(text, errors) {
  if (text === undefined || text === null) return;
  const form = `window must be null or "from,to" in seconds, such as "2,10" (an empty end: the run's end)`;
  if (typeof text !== 'string' || text.length > MAX_PARAM) {
    errors.push(`${form}; it is ${shown(text)}`);
    return;
  }
  const parts = text.split(',');
  if (parts.length !== 2) {
    errors.push(`${form}; it is ${shown(text)}`);
    return;
  }
  const problem = windowProblem(parts[0].trim(), parts[1].trim());
  if (problem) errors.push(`window ${shown(text)}: ${problem}`);
}

/** The problems `errors` in one line of words: the first few, and how many more. */
export function listProblems(errors) {
  const more = errors.length - LISTED;
  return errors.slice(0, LISTED).join('; ') + (more > 0 ? `; and ${more} more` : '');
}
