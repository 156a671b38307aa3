// Pinned runs: the "Pin" button keeps the current runs of every enabled scheme as
// a reference, drawn dashed in its scheme's colour on every chart and given a
// column per scheme in the metrics table. A pin's label says what differs from the
// current scenario ("k = 16"), so it changes as the reader edits. Pins survive a
// preset or plant change (a pin of another plant is listed, not drawn) and live in
// the permalink as scenario differences; a pin from a link is simulated again.
import { $ } from './dom.js';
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

/** Methods of the page's App. */
export const pins = {
  buildPins() {
    this.nextPinId = 1;
    for (const pin of this.state.pins) {
      pin.id = this.nextPinId++;
      pin.plant = this.presets.find((p) => p.name === pin.preset).plant;
      pin.results = null; // simulated after the first run
    }
    $('pin').addEventListener('click', () => this.pinCurrent());
    this.renderPins();
  },

  pinCurrent() {
    const shown = this.enabledWithResults();
    if (document.body.dataset.state !== 'done' || !shown.length) return;
    if (this.state.pins.length >= MAX_PINS) {
      this.note(`At most ${MAX_PINS} pins: remove one to pin these runs.`);
      return;
    }
    const pin = {
      id: this.nextPinId++,
      plant: this.plant.name,
      preset: this.state.preset,
      schemes: shown.map((s) => s.name),
      overrides: { ...this.state.overrides },
      scenario: this.scenarioUsed,
      results: new Map(shown.map((s) => [s.name, this.results.get(s.name)])),
    };
    this.state.pins.push(pin);
    this.showPin(pin);
    this.writeUrl();
    this.draw();
    this.note(`Pinned ${shown.length} run(s) as pin ${pin.id}; change a control to compare.`);
  },

  removePin(id) {
    this.state.pins = this.state.pins.filter((p) => p.id !== id);
    this.charts?.unpin(id);
    this.writeUrl();
    this.draw();
  },

  /** The pins drawn on this plant's charts, with their runs. */
  shownPins() {
    return this.state.pins.filter((p) => p.plant === this.plant.name && p.results);
  },

  /** "pin 2: k = 16, ρ = 0.5": the fields in which the pin's scenario differs from
   *  the current one. */
  pinLabel(pin) {
    if (pin.plant !== this.plant.name) return `pin ${pin.id}: ${pin.preset} (${this.catalog.get(pin.plant).plant.label})`;
    const current = this.scenarioUsed;
    if (!current || !pin.scenario) return `pin ${pin.id}`;
    const names = shortNames(this.fields);
    const differences = [];
    for (const f of this.fields) {
      const mine = fieldText(f, getPath(pin.scenario, f.path));
      if (mine !== fieldText(f, getPath(current, f.path))) differences.push(`${names.get(f.path)} = ${mine}`);
    }
    const shown = differences.slice(0, 2).join(', ');
    const more = differences.length > 2 ? ` +${differences.length - 2} more` : '';
    return `pin ${pin.id}: ${differences.length ? shown + more : 'same scenario'}`;
  },

  /** Puts the runs of `pin` on the charts. */
  showPin(pin) {
    const label = this.pinLabel(pin);
    for (const [scheme, data] of pin.results) this.charts.pin(pin.id, label, scheme, data.columns);
  },

  /** Gives every shown pin its label against the current scenario. */
  relabelPins() {
    for (const pin of this.shownPins()) this.charts.labelPin(pin.id, this.pinLabel(pin));
  },

  renderPins() {
    const list = $('pins');
    list.replaceChildren();
    for (const pin of this.state.pins) {
      const li = document.createElement('li');
      li.dataset.pin = String(pin.id);
      li.dataset.ready = String(Boolean(pin.results));
      const text = document.createElement('span');
      text.textContent = this.pinLabel(pin) + (pin.results ? '' : pin.plant === this.plant.name ? ' (simulating…)' : ' (not shown on this plant)');
      const remove = document.createElement('button');
      remove.type = 'button';
      remove.className = 'unpin';
      remove.textContent = '×';
      remove.setAttribute('aria-label', `Remove pin ${pin.id}`);
      remove.addEventListener('click', () => this.removePin(pin.id));
      li.append(text, remove);
      list.append(li);
    }
    $('pin').disabled = document.body.dataset.state !== 'done' || this.enabledWithResults().length === 0;
  },

  /** Simulates the pins of this plant that came from a link, one after another;
   *  a newer run cancels this, and the next finished run takes it up again. */
  async simulatePins() {
    for (const pin of this.state.pins.filter((p) => p.plant === this.plant.name && !p.results)) {
      const { scenario, errors } = this.scenarioOf(pin.preset, pin.overrides);
      if (!scenario) {
        this.state.pins = this.state.pins.filter((p) => p !== pin);
        this.note(`Pin ${pin.id} dropped: ${Object.values(errors).join('; ')}`);
        this.writeUrl();
        this.renderPins();
        continue;
      }
      const results = new Map();
      const outcome = await this.runner.run(scenario, pin.schemes, {
        onProgress: () => {},
        onChunk: () => {},
        onResult: (scheme, data) => {
          if (scheme !== null && data.type !== 'failed') results.set(scheme, data);
        },
      });
      if (outcome.cancelled) return;
      pin.scenario = scenario;
      pin.results = new Map(pin.schemes.filter((s) => results.has(s)).map((s) => [s, results.get(s)]));
      this.showPin(pin);
      this.draw();
    }
  },
};
