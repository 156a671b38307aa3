// The saved state (www/js/saved-state.js) on the page's scenario model, in node on
// the WASM build's catalog: written in one fixed order, read back to the same
// state, and a malformed one refused whole with each problem named.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import './wasm.mjs';
import { ScenarioModel } from '../../www/js/model.js';
import { readWholeState, wholeState } from '../../www/js/saved-state.js';

/** The scenario model of a page opened at `url` (its query and hash). */
function modelAt(url) {
  globalThis.location = new URL(url, 'http://localhost/');
  return new ScenarioModel();
}

const PIN = encodeURIComponent('preset=kappa-c&schemes=smc,direct&sim.t_f=1&direct.k=4');
const LINK = `#preset=kappa-c&schemes=smc,direct&sim.t_f=1&direct.k=12&task.kappa_c=1.3,1.3&view=side&window=0.1,0.9&scales=torque1:bounds&pin=${PIN}&ensemble=seeds%3D2&map=vary%3Ddirect.k%3D4%3A16%3A2`;

test('one state is one set of bytes, whatever order the link gave it in, and it reads back to itself', () => {
  const saved = wholeState(modelAt(LINK));
  assert.deepEqual(Object.keys(saved), ['format', 'version', 'plant', 'preset', 'fields', 'schemes', 'view', 'window', 'scales', 'pins', 'ensemble', 'map', 'lesson']);
  assert.equal(saved.format, 'els-playground-state');
  assert.equal(saved.version, 2);
  assert.equal(saved.lesson, null);
  assert.deepEqual(saved.schemes, ['direct', 'smc']);
  assert.deepEqual(saved.pins, [{ preset: 'kappa-c', schemes: ['direct', 'smc'], fields: { 'direct.k': '4', 'sim.t_f': '1' } }]);
  assert.equal(saved.ensemble, 'seeds=2');
  // The same state from a link in another order: the same bytes.
  const shuffled = `#map=vary%3Ddirect.k%3D4%3A16%3A2&ensemble=seeds%3D2&pin=${PIN}&scales=torque1:bounds&window=0.1,0.9&view=side&task.kappa_c=1.3,1.3&direct.k=12&sim.t_f=1&schemes=direct,smc&preset=kappa-c`;
  assert.equal(JSON.stringify(wholeState(modelAt(shuffled))), JSON.stringify(saved));
  // Restored on a page that opened elsewhere, it is that state.
  const other = modelAt('?plant=vessel');
  const result = other.restore(structuredClone(saved), 'student');
  assert.equal(result.errors, undefined);
  assert.equal(result.plantChanged, true);
  assert.equal(JSON.stringify(wholeState(other)), JSON.stringify(saved));
  assert.equal(other.plant.name, saved.plant);
  assert.deepEqual(other.scenario().errors, {});
});

test('a malformed state is refused whole, every problem named, and the page\'s state is unchanged', () => {
  const model = modelAt(LINK);
  const saved = wholeState(model);
  const before = JSON.stringify(saved);
  const { plant } = saved;
  const cases = [
    [[1, 2], /^a saved state is a JSON object whose format is "els-playground-state"; this is a list$/],
    [{ ...saved, format: 'other' }, /^format must be "els-playground-state" \(it is "other"\)$/],
    [{ ...saved, version: 3 }, /^version 3 is not known: this page reads versions 1 and 2$/],
    [(({ version, ...rest }) => rest)(saved), /^version is missing: this page reads versions 1 and 2$/],
    [{ ...saved, version: 1, embed: true }, /^unknown key "lesson"; unknown key "embed"$/],
    [(({ lesson, ...rest }) => rest)(saved), /^the key "lesson" is missing$/],
    [{ ...saved, lesson: { name: 'sampling', step: 0, answered: [], passed: [] } }, /^lesson "sampling": this page shows no lesson/],
    [(({ view, ...rest }) => rest)(saved), /^the key "view" is missing$/],
    [{ ...saved, plant: 'zeppelin' }, /^plant must be one of .* \(it is "zeppelin"\)$/],
    [{ ...saved, preset: 'nonsense' }, /^preset: unknown preset "nonsense"$/],
    [{ ...saved, preset: 'vessel-at-rest' }, new RegExp(`^preset "vessel-at-rest" is of the vessel plant, not of ${plant} \\(the ${plant} plant's presets: kappa-c, `)],
    [{ ...saved, fields: { 'plant.bogus': '1', __proto__: null } }, /^fields: unknown field "plant\.bogus"$/],
    [{ ...saved, fields: { 'direct.k': { value: 3 } } }, /^fields: "direct\.k" must be text, a number or a list of numbers \(it is an object\)$/],
    [{ ...saved, fields: { 'direct.k': '1'.repeat(201) } }, /^fields: "direct\.k" is longer than 200 characters$/],
    [{ ...saved, fields: 'direct.k=5' }, /^fields must be an object of field paths and values/],
    [{ ...saved, schemes: 'direct' }, /^schemes must be a list of scheme names/],
    [{ ...saved, schemes: ['direct', 'bogus'] }, /^schemes: unknown scheme "bogus" \(the schemes: direct, /],
    [{ ...saved, view: 'stacked' }, /^view must be "overlay" or "side" \(it is "stacked"\)$/],
    [{ ...saved, window: '5,1' }, /^window "5,1": the end "1" must be a number of seconds after the start$/],
    [{ ...saved, window: '1,2,3' }, /^window must be null or "from,to" in seconds/],
    [{ ...saved, scales: { bogus: 'fit' } }, /^unknown signal "bogus" in scales/],
    [{ ...saved, scales: { torque1: 'huge' } }, /^the scale of "torque1" must be one of fit, bounds \(it is "huge"\)$/],
    [{ ...saved, pins: Array(7).fill(saved.pins[0]) }, /^pins: at most 6 \(there are 7\)$/],
    [{ ...saved, pins: [{ ...saved.pins[0], label: 'x' }] }, /^pin 1: unknown key "label"$/],
    [{ ...saved, pins: [{ ...saved.pins[0], preset: 'vessel-at-rest', fields: { 'plant.m1': '2' } }] }, /^pin 1: fields: "plant\.m1" is not a field of the vessel plant$/],
    [{ ...saved, ensemble: 20 }, /^ensemble must be null or a definition's text/],
  ];
  for (const [value, says] of cases) {
    const result = model.restore(value, 'student');
    assert.equal(result.state, undefined);
    assert.match(result.errors?.join('; ') ?? '', says, JSON.stringify(value).slice(0, 120));
    assert.equal(JSON.stringify(wholeState(model)), before);
  }
  // A field's invalid value, in a pin too, in the words of the field's control.
  const invalid = model.restore({ ...saved, fields: { 'direct.k': '-1' }, pins: [{ ...saved.pins[0], fields: { 'task.kappa_c': '1' } }] }, 'student');
  assert.match(invalid.errors[0], /^direct\.k: k, .* = -1: must be /);
  assert.match(invalid.errors[1], /^pin 1: task\.kappa_c: κ_c, .*: needs 2 values, one per degree of freedom$/);
  assert.equal(JSON.stringify(wholeState(model)), before);
  // The reader alone, without the model's field checks.
  assert.equal(readWholeState({ ...saved, fields: { 'direct.k': '-1' } }, model.stateNames).errors, undefined);
});

test('a version 1 state (before lessons) is read as one without a lesson\'s progress', () => {
  const model = modelAt(LINK);
  const { lesson, ...v1 } = { ...wholeState(model), version: 1 };
  const other = modelAt('?plant=vessel');
  const result = other.restore(v1, 'student');
  assert.equal(result.errors, undefined);
  assert.equal(result.lesson, null);
  assert.equal(JSON.stringify(wholeState(other)), JSON.stringify(wholeState(model)));
});

test('a lesson\'s progress is checked against the lesson the page shows, and written in one order', () => {
  const model = modelAt('?lesson=demo&preset=kappa-c');
  // The lesson panel's part: the lesson's name, its steps (what each has) and its progress.
  const steps = [{ question: null, check: null }, { question: { kind: 'choice' }, check: null }, { question: { kind: 'number' }, check: { goal: 'g' } }];
  let progress = { name: 'demo', step: 2, answered: [2, 1], passed: [2] };
  model.lesson = { name: 'demo', steps, progress: () => progress };
  const saved = wholeState(model);
  assert.deepEqual(saved.lesson, progress);
  const read = readWholeState(saved, model.stateNames, model.lesson);
  assert.deepEqual(read.lesson, { name: 'demo', step: 2, answered: [1, 2], passed: [2] });
  // Restoring keeps the page's lesson (the URL's lesson=) and hands the progress on.
  const result = model.restore(saved, 'student');
  assert.deepEqual(result.lesson, read.lesson);
  assert.equal(model.state.lesson, 'demo');
  const cases = [
    [{ name: 'other', step: 0, answered: [], passed: [] }, /^lesson "other": this page shows the lesson "demo"$/],
    ['demo', /^lesson must be null or \{ "name", "step", "answered", "passed" \} \(it is "demo"\)$/],
    [{ name: 'demo', step: 0, answered: [], passed: [], score: 3 }, /^lesson: unknown key "score"$/],
    [{ name: 'demo', step: 0, answered: [] }, /^lesson: the key "passed" is missing$/],
    [{ name: 'demo', step: 3, answered: [], passed: [] }, /^lesson: step must be a step of "demo", from 0 to 2 \(it is 3\)$/],
    [{ name: 'demo', step: 1.5, answered: [], passed: [] }, /^lesson: step must be a step of "demo", from 0 to 2 \(it is 1\.5\)$/],
    [{ name: 'demo', step: 0, answered: [1, 1], passed: [] }, /^lesson: answered must be a list of distinct steps from 0 to 2 \(it is a list\)$/],
    [{ name: 'demo', step: 0, answered: [0], passed: [] }, /^lesson: answered: step 0 has no question$/],
    [{ name: 'demo', step: 0, answered: [], passed: [1] }, /^lesson: passed: step 1 has no check$/],
    [{ name: 'demo', step: 0, answered: '1', passed: [] }, /^lesson: answered must be a list of distinct steps/],
  ];
  for (const [lesson, says] of cases) {
    const before = JSON.stringify(wholeState(model));
    const refused = model.restore({ ...saved, lesson }, 'student');
    assert.match(refused.errors?.join('; ') ?? '', says, JSON.stringify(lesson));
    assert.equal(JSON.stringify(wholeState(model)), before);
  }
  progress = null;
  assert.equal(model.restore({ ...saved, lesson: null }, 'student').lesson, null);
});

test('in an embed a locked field keeps its value and the lesson\'s plant stays', () => {
  const model = modelAt('?embed=1&preset=kappa-c&schemes=direct&controls=direct.k&locked=task.kappa_c&task.kappa_c=1.5,1.5');
  const saved = wholeState(model);
  const result = model.restore({ ...saved, fields: { 'task.kappa_c': '0.5,0.5', 'direct.k': '7' } }, 'course');
  assert.deepEqual(result.kept, ['task.kappa_c']);
  assert.deepEqual(wholeState(model).fields, { 'task.kappa_c': '1.5,1.5', 'direct.k': '7' });
  assert.deepEqual(model.state.locked, ['task.kappa_c']);
  assert.equal(model.state.embed, true);
  const vessel = wholeState(modelAt('?plant=vessel'));
  assert.match(model.restore(vessel, 'course').errors.join('; '), /^plant vessel: this frame's lesson keeps its plant, two_link_arm$/);
});
