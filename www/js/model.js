// The scenario model: the module's catalog (plants, presets, fields, schemes and the
// signals each plant's charts show), which plant and preset the page is on, the
// fields the user changed (as text, validated like typed input), the scenario they
// make, its permalink and its saved state (saved-state.js). It knows nothing of the
// DOM but the URL. In an embed it also decides, for every path that changes fields,
// which fields that path may change (`mayChange`, `hold`).
import { forms, validateScenario, schemes as schemeList, plants as plantList, fields as fieldList, presets as presetList, Charts } from '../pkg/els_playground.js';
import { fieldText, parseField, withLabels } from './controls.js';
import { blankState, getPath, setPath, readState, writeHash } from './state.js';
import { readWholeState } from './saved-state.js';

/** The parts of a link that set up a lesson in an embed: fixed for the frame's life,
 *  whatever Back, Forward or a new hash says. */
const LESSON = ['embed', 'plots', 'controls', 'locked', 'origins', 'lesson'];

export class ScenarioModel {
  /** Reads the catalog from the module and the state from the page's URL. */
  constructor() {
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
    // The names a URL or a saved state may use, to read it now and after Back or
    // Forward; `byPlant` those of each plant.
    this.stateNames = {
      fieldPaths: everywhere((c) => c.fields.map((f) => f.path)),
      schemeNames: this.schemes.map((s) => s.name),
      presetNames: this.presets.map((p) => p.name),
      signalNames: everywhere((c) => c.signals),
      plantNames: this.plants.map((p) => p.name),
      shownAtFirst: this.schemes.filter((s) => s.shown_at_first).map((s) => s.name),
      scaleNames: forms().scales,
      byPlant: new Map([...this.catalog].map(([name, c]) => [name, {
        presetNames: c.presets.map((p) => p.name),
        fieldPaths: c.fields.map((f) => f.path),
        signalNames: c.signals,
      }])),
    };
    this.state = readState(location, this.stateNames);
    // The fields the current step of a lesson (lesson.js) locks.
    this.lessonLocked = [];
    // The lesson shown, once lesson.js has read it: { name, steps, progress() }.
    this.lesson = null;
    this.resolvePreset();
  }

  /** The preset a link asked for; a plant without a preset opens its first one, and a
   *  link with neither opens the first plant's (the module lists the default first). */
  resolvePreset() {
    const { state } = this;
    const named = this.presets.find((p) => p.name === state.preset);
    if (named) {
      if (state.plant && state.plant !== named.plant) state.ignored.push(`plant=${state.plant} (the preset ${named.name} is for ${named.plant})`);
    } else {
      state.preset = (this.catalog.get(state.plant) ?? this.catalog.get(this.plants[0].name)).presets[0].name;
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

  /** Switches to the plant called `name` on its first preset. */
  switchPlant(name) {
    this.state.plant = name;
    this.leavePreset(this.catalog.get(name).presets[0].name);
    this.usePlant(name);
  }

  /** Whether the first screen's module simulates the plant called `name` (the
   *  explorer's module runs the others). */
  simulates(name) {
    return this.catalog.get(name)?.plant.simulates ?? true;
  }

  /** The catalog entry of the current plant. */
  entry() {
    return this.catalog.get(this.plant.name);
  }

  preset() {
    return this.presets.find((p) => p.name === this.state.preset);
  }

  /** The schemes the page runs, in the module's order. */
  enabledSchemes() {
    return this.schemes.filter((s) => this.state.schemes.includes(s.name));
  }

  /** The text each field shows: the override, or the preset's value. */
  texts() {
    const scenario = this.preset().scenario;
    const out = {};
    for (const f of this.fields) out[f.path] = this.state.overrides[f.path] ?? fieldText(f, getPath(scenario, f.path));
    return out;
  }

  /** The text each field has in the current preset. */
  presetTexts() {
    const scenario = this.preset().scenario;
    return Object.fromEntries(this.fields.map((f) => [f.path, fieldText(f, getPath(scenario, f.path))]));
  }

  /** Takes a field's new text; null returns it to the preset's value. A field the
   *  student may not change is left as it is. */
  edit(path, text) {
    if (!this.mayChange(path, 'student')) return;
    const spec = this.fieldByPath.get(path);
    const presetText = fieldText(spec, getPath(this.preset().scenario, path));
    if (text === null || text === presetText) delete this.state.overrides[path];
    else this.state.overrides[path] = text;
  }

  /** The scenario of the preset and overrides: { scenario, errors }, as `scenarioOf`. */
  scenario() {
    return this.scenarioOf(this.state.preset, this.state.overrides);
  }

  /** The scenario of the preset called `name` with the fields in `overrides` changed
   *  (as text): { scenario, errors }, the scenario null when a field is invalid. */
  scenarioOf(name, overrides) {
    const preset = this.presets.find((p) => p.name === name);
    const { fields, plant } = this.catalog.get(preset.plant);
    const scenario = structuredClone(preset.scenario);
    const errors = {};
    for (const [path, text] of Object.entries(overrides)) {
      const spec = fields.find((f) => f.path === path);
      if (!spec) continue;
      const r = parseField(spec, text, plant.dofs);
      if (r.error) errors[path] = r.error;
      else setPath(scenario, path, r.value);
    }
    if (Object.keys(errors).length === 0) {
      try {
        return { scenario: validateScenario(scenario), errors };
      } catch (err) {
        // The module names the field; an element of a per-DOF field is shown at the field.
        const path = String(err.field ?? '').replace(/\[\d+\]$/, '');
        errors[fields.some((f) => f.path === path) ? path : 'sim.t_f'] = withLabels(String(err.message ?? err), fields, plant.dofs);
      }
    }
    return { scenario: null, errors };
  }

  /** Switches to the preset `name`, dropping the changed fields; when there were
   *  some, the switch is a new history entry, so that Back brings them back. */
  leavePreset(name) {
    // In an embed the fields the student may not change keep their values (a
    // switch of plant has other fields: nothing to keep).
    const same = this.presets.find((p) => p.name === name).plant === this.plant.name;
    const { overrides, kept } = same ? this.hold(name, {}, 'student') : { overrides: {}, kept: [] };
    const dropped = Object.keys(this.state.overrides).filter((p) => !(p in overrides)).length;
    this.state.preset = name;
    this.state.overrides = overrides;
    this.keptNote(kept);
    if (dropped) {
      this.pushNextUrl = true;
      this.droppedNote = `${dropped} changed field(s) were dropped with the switch to ${name}; the browser's Back button brings them back.`;
    }
  }

  /** The note of the last change that dropped changed fields, kept locked ones or
   *  loaded a saved state, once. */
  takeDroppedNote() {
    const text = [this.loadedNote, this.droppedNote, this.heldNote].filter(Boolean).join(' ') || null;
    this.loadedNote = null;
    this.droppedNote = null;
    this.heldNote = null;
    return text;
  }

  /** Opens the preset `name` with `overrides` as a new history entry (Back returns),
   *  as the student may: returns the paths of the fields that kept their values. */
  load(name, overrides) {
    const held = this.hold(name, overrides, 'student');
    this.state.preset = name;
    this.state.overrides = held.overrides;
    this.pushNextUrl = true;
    this.keptNote(held.kept);
    return held.kept;
  }

  /** True when a change made `by` the student (the controls, a map cell, a pin,
   *  Back or Forward) or `by` the course page (the embed API's `set`) may change the
   *  field at `path` (an element `task.q0[1]` is its field's). The student may
   *  not change a field the lesson's step locks. Outside an embed anything else may
   *  change; in one, nothing may change a field `locked=` names, the student may
   *  change only the fields `controls=` names (in a lesson without `controls=`,
   *  any), and the course page any other field. */
  mayChange(path, by) {
    const { embed, controls, locked, lesson } = this.state;
    const field = path.replace(/\[\d+\]$/, '');
    if (by === 'student' && this.lessonLocked.includes(field)) return false;
    if (!embed) return true;
    if (locked?.includes(field)) return false;
    return by === 'course' || (Boolean(lesson) && !controls) || Boolean(controls?.includes(field));
  }

  /** `overrides` on the preset `name` (of this plant) as a change `by` (see
   *  `mayChange`) may make them, every field it may not change keeping the text it
   *  has in `current` (the page's now): { overrides, kept } with kept the paths of
   *  the fields that would have changed. */
  hold(name, overrides, by, current = this.texts()) {
    const scenario = this.presets.find((p) => p.name === name).scenario;
    const out = { ...overrides };
    const kept = [];
    for (const f of this.fields) {
      if (this.mayChange(f.path, by)) continue;
      const presetText = fieldText(f, getPath(scenario, f.path));
      if ((out[f.path] ?? presetText) !== current[f.path]) kept.push(f.path);
      if (current[f.path] === presetText) delete out[f.path];
      else out[f.path] = current[f.path];
    }
    return { overrides: out, kept };
  }

  /** "κ_c, output bound is set by the course page: it keeps 1.22,1.22." for the
   *  fields at `paths`. */
  keptText(paths) {
    const texts = this.texts();
    return paths.map((p) => `${this.fieldByPath.get(p).label} is set by the course page: it keeps ${texts[p]}.`).join(' ');
  }

  /** Keeps the words for the fields at `paths` that a change left as they were, for
   *  the next "Up to date." line. */
  keptNote(paths) {
    if (paths.length) this.heldNote = this.keptText(paths);
  }

  /** Takes the scenario from the URL again (after Back or Forward), keeping the pins;
   *  true when that changed the plant. */
  restoreFromUrl() {
    const next = readState(location, this.stateNames);
    next.pins = this.state.pins;
    const { plantChanged, kept } = this.adopt(next, 'student');
    this.keptNote(kept);
    return plantChanged;
  }

  /** The saved state `value` read and checked whole: { state } (as readWholeState
   *  gives it), or { errors } naming each problem, an invalid field value in the
   *  words the field's control would show. In an embed a state of another plant is
   *  refused: the lesson's plant stays. */
  readSaved(value) {
    const read = readWholeState(value, this.stateNames, this.lesson);
    if (read.errors) return read;
    const { state } = read;
    const errors = [];
    if (this.state.embed && state.plant !== this.plant.name) {
      errors.push(`plant ${state.plant}: this frame's lesson keeps its plant, ${this.plant.name}`);
    }
    const invalid = (where, preset, overrides) => Object.entries(this.scenarioOf(preset, overrides).errors).map(([path, message]) => `${where}${path}: ${message}`);
    errors.push(...invalid('', state.preset, state.overrides));
    state.pins.forEach((pin, i) => errors.push(...invalid(`pin ${i + 1}: `, pin.preset, pin.overrides)));
    return errors.length ? { errors } : read;
  }

  /** Makes the saved state `value` the page's state, as a change `by` the student
   *  (a file: a new history entry, so that Back returns) or the course page
   *  (`set-state`: in place, as `set` is): { plantChanged, kept, lesson } with kept
   *  the paths of the fields that kept their values (see `hold`) and lesson the
   *  state's lesson progress, for the lesson panel to take (null: none), or
   *  { errors } when it is refused (see `readSaved`), nothing changed. The page's
   *  lesson (`lesson=`) stays. Its pins are the state's, to be numbered and
   *  simulated by the pins (`Pins.replace`). */
  restore(value, by) {
    const read = this.readSaved(value);
    if (read.errors) return read;
    const result = this.adopt({ ...blankState(this.stateNames.shownAtFirst), ...read.state, lesson: this.state.lesson }, by);
    if (by === 'student') this.pushNextUrl = true;
    return { ...result, lesson: read.lesson };
  }

  /** Makes `next` (a state as readState gives it) the page's state, as a change `by`
   *  the student or the course page (see `mayChange`): in an embed the lesson's
   *  settings and plant stay, and so does every field `by` may not change.
   *  { plantChanged, kept } with kept the paths of the fields that kept their values. */
  adopt(next, by) {
    const before = this.state;
    const plantBefore = this.plant.name;
    const texts = this.texts();
    this.state = next;
    if (before.embed) for (const key of LESSON) this.state[key] = before[key];
    this.resolvePreset();
    if (!before.embed) return { plantChanged: this.plant.name !== plantBefore, kept: [] };
    // In an embed a new state changes only what `by` may change: the plant stays,
    // and so do the fields the course page locked (or, for the student, set).
    if (this.plant.name !== plantBefore) {
      this.state = before;
      this.usePlant(plantBefore);
      this.heldNote = `The plant is set by the course page: it stays ${this.plant.label}.`;
      return { plantChanged: false, kept: [] };
    }
    const held = this.hold(this.state.preset, this.state.overrides, by, texts);
    this.state.overrides = held.overrides;
    return { plantChanged: false, kept: held.kept };
  }

  /** Puts the state in the URL: in place, or as a new history entry once after a
   *  preset switch dropped changed fields. */
  writeUrl() {
    const hash = writeHash(this.state);
    if (this.pushNextUrl) history.pushState(null, '', hash);
    else history.replaceState(null, '', hash);
    this.pushNextUrl = false;
  }
}
