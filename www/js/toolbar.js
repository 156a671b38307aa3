// The toolbar and the controls: plant, preset, view, time window and permalink,
// the scheme toggles, the field controls with the preset's note and the input
// errors, the warnings a link gave, and what an embed shows of them.
import { buildControls, excerpt, fieldText } from './controls.js';
import { $, note } from './dom.js';

/** Quiet time after the last keystroke before input errors are announced, in ms. */
const ANNOUNCE_MS = 900;

/** What is wrong with a time window typed as `from` and `to` (seconds; an empty
 *  start is 0, an empty end the run's), or null when it can be read. */
function windowProblem(from, to) {
  const seconds = (t) => (t === '' ? null : Number(t));
  const a = seconds(from) ?? 0;
  const b = seconds(to);
  if (!Number.isFinite(a) || a < 0) return `Time window: the start "${excerpt(from)}" must be a number of seconds ≥ 0; the charts show the whole run.`;
  if (b !== null && !(Number.isFinite(b) && b > a)) return `Time window: the end "${excerpt(to)}" must be a number of seconds after the start; the charts show the whole run.`;
  return null;
}

export class Toolbar {
  /**
   * Edits `model` and runs its scenario in `session`. `on` holds the handlers of
   * the parts that follow the controls: plantShown(plant) once the controls show a
   * plant, plantChanged() when the reader picks another one, view() when the chart
   * layout or the time window changes.
   */
  constructor(model, session, on) {
    this.model = model;
    this.session = session;
    this.on = on;
  }

  build() {
    const { model } = this;
    const plant = $('plant');
    for (const p of model.plants) {
      const o = document.createElement('option');
      o.value = p.name;
      o.textContent = p.label;
      plant.append(o);
    }
    plant.addEventListener('change', () => {
      this.dismissLinkWarning();
      model.switchPlant(plant.value);
      this.buildFieldControls();
      this.limitControls();
      this.on.plantChanged();
      this.session.refresh();
    });
    const select = $('preset');
    select.addEventListener('change', () => {
      this.dismissLinkWarning();
      model.leavePreset(select.value);
      this.session.refresh();
    });
    // Back (or Forward) returns to an earlier scenario: the changed fields a preset
    // switch dropped come back.
    window.addEventListener('popstate', () => this.restoreFromUrl());
    for (const radio of document.querySelectorAll('input[name=view]')) {
      radio.checked = radio.value === model.state.view;
      radio.addEventListener('change', () => {
        this.dismissLinkWarning();
        model.state.view = radio.value;
        model.writeUrl();
        this.on.view();
      });
    }
    const from = $('t-from');
    const to = $('t-to');
    this.showWindow();
    const applyWindow = () => {
      this.dismissLinkWarning();
      model.state.window = from.value.trim() || to.value.trim() ? `${from.value.trim() || '0'},${to.value.trim()}` : null;
      this.checkWindow();
      model.writeUrl();
      this.on.view();
    };
    from.addEventListener('change', applyWindow);
    to.addEventListener('change', applyWindow);
    $('t-full').addEventListener('click', () => {
      from.value = '';
      to.value = '';
      applyWindow();
    });
    $('link-warning-close').addEventListener('click', () => this.dismissLinkWarning());
    this.showLinkWarning();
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
      model.writeUrl();
      try {
        await navigator.clipboard.writeText(location.href);
        note('Permalink copied to the clipboard.');
      } catch {
        note(`Permalink: ${location.href}`);
      }
    });
  }

  /** Says what the link asked for that the page ignored, until it is dismissed or
   *  the reader changes something. */
  showLinkWarning() {
    const { ignored } = this.model.state;
    $('link-warning-text').textContent = `Ignored unknown link parameters: ${ignored.join(', ')}`;
    $('link-warning').hidden = ignored.length === 0;
  }

  dismissLinkWarning() {
    $('link-warning').hidden = true;
  }

  /** Shows the state's time window in its inputs (a lesson's step sets it). */
  showWindow() {
    const { window: range } = this.model.state;
    [$('t-from').value = '', $('t-to').value = ''] = range ? range.split(',') : [];
    if (range) this.checkWindow();
  }

  /** Shows at the time window what is wrong with its texts; a window that cannot
   *  be read is dropped, so that the charts show the whole run. */
  checkWindow() {
    const from = $('t-from');
    const to = $('t-to');
    const problem = windowProblem(from.value.trim(), to.value.trim());
    const error = $('window-error');
    error.hidden = !problem;
    error.textContent = problem ?? '';
    for (const input of [from, to]) {
      input.setAttribute('aria-invalid', String(Boolean(problem)));
      input.setAttribute('aria-describedby', error.id);
    }
    if (problem) this.model.state.window = null;
  }

  /** Takes the scenario from the URL again (after Back or Forward), keeping the pins. */
  restoreFromUrl() {
    if (this.model.restoreFromUrl()) this.buildFieldControls();
    else this.fillPresets();
    this.limitControls();
    this.checkSchemeBoxes();
    this.showLinkWarning();
    this.session.refresh();
  }

  buildFieldControls() {
    const { model } = this;
    const source = model.plant.in_the_paper ? 'paper' : 'default';
    const edit = (path, text) => {
      this.dismissLinkWarning();
      model.edit(path, text);
      this.session.refresh();
    };
    this.controls = buildControls($('field-groups'), model.fields, model.plant.dofs, edit, source);
    this.fillPresets();
    $('plant').value = model.plant.name;
    this.on.plantShown(model.plant);
  }

  /** Sets the field at `path` to `value` as typing it at its control would: the
   *  runs, the permalink, the pins and an embed's locks follow as for any edit. */
  setField(path, value) {
    this.dismissLinkWarning();
    this.model.edit(path, fieldText(this.model.fieldByPath.get(path), value));
    this.session.refresh();
  }

  fillPresets() {
    const select = $('preset');
    select.replaceChildren();
    for (const p of this.model.entry().presets) {
      const o = document.createElement('option');
      o.value = p.name;
      o.textContent = p.menu;
      o.title = `${p.name}: ${p.title}`;
      select.append(o);
    }
    select.value = this.model.state.preset;
  }

  buildSchemeToggles() {
    const { model } = this;
    const box = $('scheme-toggles');
    for (const s of model.schemes) {
      const label = document.createElement('label');
      label.className = 'scheme-toggle';
      label.style.setProperty('--scheme', s.color);
      const input = document.createElement('input');
      input.type = 'checkbox';
      input.value = s.name;
      input.checked = model.state.schemes.includes(s.name);
      input.addEventListener('change', () => {
        this.dismissLinkWarning();
        model.state.schemes = model.schemes.map((x) => x.name).filter((n) => box.querySelector(`input[value="${n}"]`).checked);
        this.session.refresh();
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
  }

  /** Ticks the scheme boxes of the schemes the state enables. */
  checkSchemeBoxes() {
    for (const box of $('scheme-toggles').querySelectorAll('input')) box.checked = this.model.state.schemes.includes(box.value);
  }

  /** Shows the preset's note and every field's text and error after a change. */
  showInputs(errors) {
    const { model } = this;
    const p = model.preset();
    this.showNote(p);
    $('preset').value = p.name;
    this.controls.show(model.texts(), errors, model.presetTexts(), p.name);
    this.announce(Object.values(errors));
  }

  /** The preset's note: its plain sentence first, the full note behind "more". */
  showNote(p) {
    const presetNote = $('preset-note');
    presetNote.hidden = false;
    if (presetNote.dataset.preset === p.name) return;
    presetNote.dataset.preset = p.name;
    presetNote.replaceChildren();
    const lead = document.createElement('span');
    lead.className = 'note-lead';
    lead.textContent = p.lead;
    const detail = document.createElement('span');
    detail.className = 'note-text';
    detail.id = 'preset-detail';
    const link = document.createElement('a');
    link.href = 'docs/reproduction.md';
    link.textContent = 'Read the reproduction study.';
    detail.append(p.description + ' ', link);
    const more = document.createElement('button');
    more.type = 'button';
    more.className = 'more';
    more.setAttribute('aria-controls', detail.id);
    const open = (on) => {
      this.noteOpen = on;
      detail.hidden = !on;
      presetNote.classList.toggle('open', on);
      more.textContent = on ? 'less' : 'more';
      more.setAttribute('aria-expanded', String(on));
    };
    more.addEventListener('click', () => open(!this.noteOpen));
    open(Boolean(this.noteOpen));
    presetNote.append(lead, ' ', more, detail);
  }

  /** Says the input errors to a screen reader once typing pauses, not per keystroke. */
  announce(messages) {
    clearTimeout(this.announceTimer);
    this.announceTimer = setTimeout(() => {
      const text = messages.join(' ');
      if (text !== this.announced) $('announce').textContent = text;
      this.announced = text;
    }, ANNOUNCE_MS);
  }

  /** In an embed, shows only the fields `controls=` names (editable) and `locked=`
   *  names (shown, read-only), all of them in a lesson without `controls=`; the
   *  fields a lesson's step locks are read-only. */
  limitControls() {
    const { embed, controls, locked, lesson } = this.model.state;
    const held = [...(locked ?? []), ...this.model.lessonLocked];
    if (!embed) {
      if (lesson) this.controls.lock(held);
      return;
    }
    const editable = controls ? controls.filter((c) => c !== 'schemes') : [];
    this.controls.only(lesson && !controls ? null : [...editable, ...held]);
    this.controls.lock(held);
  }

  /** Shows only the sections `plots=` (or a lesson's step) names, when it names any. */
  showSections() {
    const { plots } = this.model.state;
    const sections = { arm: 'arm-section', metrics: 'metrics-section', status: 'statuses', rates: 'rate-section', ensemble: 'ens-section', map: 'map-section', claims: 'claims-section' };
    for (const [name, id] of Object.entries(sections)) $(id).hidden = Boolean(plots) && !plots.includes(name);
  }

  applyEmbed() {
    const { embed, controls, locked, lesson } = this.model.state;
    document.body.classList.toggle('embed', embed);
    if (!embed) return;
    // A lesson without controls= lets the student change every field and scheme.
    const open = Boolean(lesson) && !controls;
    $('controls').hidden = !controls && !locked && !open;
    $('scheme-toggles').hidden = !open && !(controls ?? []).includes('schemes');
    this.limitControls();
    this.showSections();
  }
}
