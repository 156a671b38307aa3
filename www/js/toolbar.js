// The toolbar and the controls: plant, preset, view, time window and permalink,
// the scheme toggles and the field controls, and what an embed shows of them.
import { buildControls } from './controls.js';
import { $ } from './dom.js';
import { readState } from './state.js';

/** Methods of the page's App. */
export const toolbar = {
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
      this.leavePreset(this.catalog.get(plant.value).presets[0].name);
      this.usePlant(plant.value);
      this.buildFieldControls();
      this.limitControls();
      this.state.map = null;
      this.fillMapChoices();
      this.refresh();
    });
    const select = $('preset');
    select.addEventListener('change', () => {
      this.leavePreset(select.value);
      this.refresh();
    });
    // Back (or Forward) returns to an earlier scenario: the changed fields a preset
    // switch dropped come back.
    window.addEventListener('popstate', () => this.restoreFromUrl());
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
    // On a phone the fields open as a sheet over the lower half, the charts above it.
    const sheet = (open) => {
      document.body.classList.toggle('sheet-open', open);
      $('open-controls').setAttribute('aria-expanded', String(open));
      if (open) {
        // The charts above the sheet, so that an edit's effect shows where it is made.
        $('plots').scrollIntoView({ block: 'start' });
        $('close-controls').focus({ preventScroll: true });
      } else {
        $('open-controls').focus();
      }
    };
    $('open-controls').addEventListener('click', () => sheet(true));
    $('close-controls').addEventListener('click', () => sheet(false));
    $('copy-link').addEventListener('click', async () => {
      this.writeUrl();
      try {
        await navigator.clipboard.writeText(location.href);
        this.note('Permalink copied to the clipboard.');
      } catch {
        this.note(`Permalink: ${location.href}`);
      }
    });
  },

  /** Switches to the preset `name`, dropping the changed fields; when there were
   *  some, the switch is a new history entry, so that Back brings them back. */
  leavePreset(name) {
    const dropped = Object.keys(this.state.overrides).length;
    this.state.preset = name;
    this.state.overrides = {};
    if (dropped) {
      this.pushNextUrl = true;
      this.droppedNote = `${dropped} changed field(s) were dropped with the switch to ${name}; the browser's Back button brings them back.`;
    }
  },

  /** Takes the scenario from the URL again (after Back or Forward), keeping the pins. */
  restoreFromUrl() {
    const pins = this.state.pins;
    const plantBefore = this.plant.name;
    this.state = readState(location, this.stateNames);
    this.state.pins = pins;
    this.resolvePreset();
    if (this.plant.name !== plantBefore) this.buildFieldControls();
    else this.fillPresets();
    this.limitControls();
    for (const box of $('scheme-toggles').querySelectorAll('input')) box.checked = this.state.schemes.includes(box.value);
    this.refresh();
  },

  buildFieldControls() {
    const source = this.plant.in_the_paper ? 'paper' : 'default';
    this.controls = buildControls($('field-groups'), this.fields, this.plant.dofs, (path, text) => this.edit(path, text), source);
    this.fillPresets();
    $('plant').value = this.plant.name;
    $('arm-canvas').setAttribute('aria-label', `${this.plant.label} at the cursor time`);
    $('arm-section').classList.toggle('no-view', !this.views[this.plant.name]);
  },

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
  },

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
        this.refresh();
      });
      const swatch = document.createElement('span');
      swatch.className = 'swatch';
      swatch.setAttribute('aria-hidden', 'true');
      // What the scheme is, shown on hover, focus and tap, and read with the box.
      const explain = document.createElement('span');
      explain.className = 'explain';
      explain.id = `explain-${s.name}`;
      explain.setAttribute('role', 'tooltip');
      explain.textContent = s.description;
      input.setAttribute('aria-describedby', explain.id);
      label.append(input, swatch, ` ${s.label}`, explain);
      box.append(label);
    }
  },

  /** In an embed, shows only the fields `controls=` names (editable) and `locked=`
   *  names (shown, read-only). */
  limitControls() {
    const { embed, controls, locked } = this.state;
    if (!embed) return;
    const editable = controls ? controls.filter((c) => c !== 'schemes') : [];
    this.controls.only([...editable, ...(locked ?? [])]);
    this.controls.lock(locked ?? []);
  },

  applyEmbed() {
    const { embed, controls, plots } = this.state;
    document.body.classList.toggle('embed', embed);
    if (!embed) return;
    $('controls').hidden = !controls && !this.state.locked;
    $('scheme-toggles').hidden = !(controls ?? []).includes('schemes');
    this.limitControls();
    if (plots) {
      $('arm-section').hidden = !plots.includes('arm');
      $('metrics-section').hidden = !plots.includes('metrics');
      $('statuses').hidden = !plots.includes('status');
      $('rate-section').hidden = !plots.includes('rates');
      $('ens-section').hidden = !plots.includes('ensemble');
      $('map-section').hidden = !plots.includes('map');
    }
  }
};
