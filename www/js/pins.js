// Pinned runs: the "Pin" button keeps the current runs of every enabled scheme as
// a reference, drawn dashed in its scheme's colour on every chart and given a
// column per scheme in the metrics table. A pin's label says what differs from the
// current scenario ("k = 16"), so it changes as the reader edits. Pins survive a
// preset or plant change (a pin of another plant is listed, not drawn) and live in
// the permalink and the saved state as scenario differences; a pin from a link or
// a saved state is simulated again.
import { $, note } from './dom.js';
import { fieldText } from './controls.js';
import { MAX_PINS, getPath } from './state.js';

/** The short name of a field in a pin's label: its symbol as the catalog gives it
 *  ("k" for "k, direct gain"), its label for a field without one, or its path
 *  where two fields share the name. */
function shortNames(fields) {
  const symbol = (f) => f.symbol || f.label;
  const count = new Map();
  for (const f of fields) count.set(symbol(f), (count.get(symbol(f)) ?? 0) + 1);
  return new Map(fields.map((f) => [f.path, count.get(symbol(f)) > 1 ? f.path : symbol(f)]));
}

export class Pins {
  /** Keeps the pins in the state of `model`, pinned from and drawn on the charts of
   *  `session`; `redraw()` draws the charts again after a pin comes or goes. */
  constructor(model, session, redraw) {
    this.model = model;
    this.session = session;
    this.redraw = redraw;
  }

  /** Every pin, of any plant, in the order pinned. */
  all() {
    return this.model.state.pins;
  }

  build() {
    this.number('student');
    $('pin').addEventListener('click', () => this.pinCurrent());
    this.render();
  }

  /** Numbers the pins of the state (a link's or a saved state's: each its preset,
   *  schemes and changed fields) from 1, each to be simulated after the next run.
   *  In an embed a pin of this plant differs only in what `by` may change (the
   *  student, or the course page: see the scenario model's `mayChange`). */
  number(by) {
    this.nextId = 1;
    for (const pin of this.all()) {
      pin.id = this.nextId++;
      pin.plant = this.model.presets.find((p) => p.name === pin.preset).plant;
      pin.results = null;
      if (pin.plant === this.model.plant.name) pin.overrides = this.model.hold(pin.preset, pin.overrides, by).overrides;
    }
  }

  /** After the model took a saved state: takes the charts' pins `old` off and the
   *  state's pins in their place (see `number`). */
  replace(old, by) {
    for (const pin of old) this.session.charts?.unpin(pin.id);
    this.number(by);
    this.render();
  }

  pinCurrent() {
    const { model, session } = this;
    const shown = session.enabledWithResults();
    if (!session.done || !shown.length) return;
    if (this.all().length >= MAX_PINS) {
      note(`At most ${MAX_PINS} pins: remove one to pin these runs.`);
      return;
    }
    const pin = {
      id: this.nextId++,
      plant: model.plant.name,
      preset: model.state.preset,
      schemes: shown.map((s) => s.name),
      overrides: { ...model.state.overrides },
      scenario: session.scenarioUsed,
      results: new Map(shown.map((s) => [s.name, session.results.get(s.name)])),
    };
    this.all().push(pin);
    this.show(pin);
    model.writeUrl();
    this.redraw();
    note(`Pinned ${shown.length} run(s) as pin ${pin.id}; change a control to compare.`);
  }

  remove(id) {
    this.model.state.pins = this.all().filter((p) => p.id !== id);
    this.session.charts?.unpin(id);
    this.model.writeUrl();
    this.redraw();
  }

  /** The pins drawn on this plant's charts, with their runs. */
  shown() {
    return this.all().filter((p) => p.plant === this.model.plant.name && p.results);
  }

  /** "pin 2: k = 16, ρ = 0.5": the fields in which the pin's scenario differs from
   *  the current one. */
  label(pin) {
    const { model } = this;
    if (pin.plant !== model.plant.name) return `pin ${pin.id}: ${pin.preset} (${model.catalog.get(pin.plant).plant.label})`;
    const current = this.session.scenarioUsed;
    if (!current || !pin.scenario) return `pin ${pin.id}`;
    const names = shortNames(model.fields);
    const differences = [];
    for (const f of model.fields) {
      const mine = fieldText(f, getPath(pin.scenario, f.path));
      if (mine !== fieldText(f, getPath(current, f.path))) differences.push(`${names.get(f.path)} = ${mine}`);
    }
    const shown = differences.slice(0, 2).join(', ');
    const more = differences.length > 2 ? ` +${differences.length - 2} more` : '';
    return `pin ${pin.id}: ${differences.length ? shown + more : 'same scenario'}`;
  }

  /** Puts the runs of `pin` on the charts. */
  show(pin) {
    const label = this.label(pin);
    for (const [scheme, data] of pin.results) this.session.charts.pin(pin.id, label, scheme, data.columns);
  }

  /** Puts every shown pin on new charts. */
  showAll() {
    for (const pin of this.shown()) this.show(pin);
  }

  /** Gives every shown pin its label against the current scenario. */
  relabel() {
    for (const pin of this.shown()) this.session.charts.labelPin(pin.id, this.label(pin));
  }

  render() {
    const list = $('pins');
    list.replaceChildren();
    for (const pin of this.all()) {
      const li = document.createElement('li');
      li.dataset.pin = String(pin.id);
      li.dataset.ready = String(Boolean(pin.results));
      const text = document.createElement('span');
      text.textContent = this.label(pin) + (pin.results ? '' : pin.plant === this.model.plant.name ? ' (simulating…)' : ' (not shown on this plant)');
      const remove = document.createElement('button');
      remove.type = 'button';
      remove.className = 'unpin';
      remove.textContent = '×';
      remove.setAttribute('aria-label', `Remove pin ${pin.id}`);
      remove.addEventListener('click', () => this.remove(pin.id));
      li.append(text, remove);
      list.append(li);
    }
    $('pin').disabled = !this.session.done || this.session.enabledWithResults().length === 0;
  }

  /** Simulates the pins of this plant not yet simulated (a link's or a saved
   *  state's), one after another; a newer run cancels this, and the next finished
   *  run takes it up again. */
  async simulate() {
    const { model, session } = this;
    for (const pin of this.all().filter((p) => p.plant === model.plant.name && !p.results)) {
      // A pin removed or replaced (by a saved state) meanwhile is not simulated.
      if (!this.all().includes(pin)) continue;
      const { scenario, errors } = model.scenarioOf(pin.preset, pin.overrides);
      if (!scenario) {
        model.state.pins = this.all().filter((p) => p !== pin);
        note(`Pin ${pin.id} dropped: ${Object.values(errors).join('; ')}`);
        model.writeUrl();
        this.render();
        continue;
      }
      const results = new Map();
      const outcome = await session.runner.run(scenario, pin.schemes, {
        onProgress: () => {},
        onChunk: () => {},
        onResult: (scheme, data) => {
          if (scheme !== null && data.type !== 'failed') results.set(scheme, data);
        },
      });
      if (outcome.cancelled) return;
      if (!this.all().includes(pin)) continue;
      pin.scenario = scenario;
      pin.results = new Map(pin.schemes.filter((s) => results.has(s)).map((s) => [s, results.get(s)]));
      this.show(pin);
      this.redraw();
    }
  }
}
