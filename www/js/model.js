// The scenario model: which plant and preset the page is on, the fields the user
// changed (as text, validated like typed input), the scenario they make, and its
// permalink.
import { validateScenario } from '../pkg/els_playground.js';
import { fieldText, parseField, withLabels } from './controls.js';
import { $ } from './dom.js';
import { getPath, setPath, writeHash } from './state.js';

/** Methods of the page's App. */
export const model = {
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
  },

  /** Takes the fields, signals and presets of the plant called `name`. */
  usePlant(name) {
    const entry = this.catalog.get(name);
    this.plant = entry.plant;
    this.fields = entry.fields;
    this.signals = entry.signals;
    this.fieldByPath = new Map(this.fields.map((f) => [f.path, f]));
  },

  preset() {
    return this.presets.find((p) => p.name === this.state.preset);
  },

  /** The text each field shows: the override, or the preset's value. */
  texts() {
    const scenario = this.preset().scenario;
    const out = {};
    for (const f of this.fields) out[f.path] = this.state.overrides[f.path] ?? fieldText(f, getPath(scenario, f.path));
    return out;
  },

  /** The text each field has in the current preset. */
  presetTexts() {
    const scenario = this.preset().scenario;
    return Object.fromEntries(this.fields.map((f) => [f.path, fieldText(f, getPath(scenario, f.path))]));
  },

  /** Takes a field's new text; null returns it to the preset's value. */
  edit(path, text) {
    const spec = this.fieldByPath.get(path);
    const presetText = fieldText(spec, getPath(this.preset().scenario, path));
    if (text === null || text === presetText) delete this.state.overrides[path];
    else this.state.overrides[path] = text;
    this.refresh();
  },

  /** Builds the scenario from preset and overrides; null with `this.errors` set when invalid. */
  scenario() {
    return this.scenarioOf(this.state.preset, this.state.overrides);
  },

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
  },

  /** Puts the state in the URL: in place, or as a new history entry once after a
   *  preset switch dropped changed fields. */
  writeUrl() {
    const hash = writeHash(this.state);
    if (this.pushNextUrl) history.pushState(null, '', hash);
    else history.replaceState(null, '', hash);
    this.pushNextUrl = false;
  }
};
