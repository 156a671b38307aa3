// The toolbar and the controls: plant, preset, view, time window, permalink and the
// saved state's file (save, load), the scheme toggles, the field controls with the
// preset's note and the input errors, the warnings a link or a file gave, and what
// an embed shows of them.
import { buildControls, fieldText } from './controls.js';
import { $, note } from './dom.js';
import { download } from './plots.js';
import { excerpt, windowProblem } from './state.js';
import { MAX_FILE_BYTES, listProblems, wholeState } from './saved-state.js';

/** Quiet time after the last keystroke before input errors are announced, in ms. */
const ANNOUNCE_MS = 900;

export class Toolbar {
  /**
   * Edits `model` and runs its scenario in `session`. `on` holds the handlers of
   * the parts that follow the controls: plantShown(plant) once the controls show a
   * plant, plantChanged() when the reader picks another one, view() when the chart
   * layout or the time window changes, and restore(value, by) to make a saved
   * state the page's (the page's restore: { errors } when it refuses it).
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
      radio.addEventListener('change', () => {
        this.dismissLinkWarning();
        model.state.view = radio.value;
        model.writeUrl();
        this.on.view();
      });
    }
    const from = $('t-from');
    const to = $('t-to');
    this.showView();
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
    $('save-state').addEventListener('click', () => {
      const name = `els-state-${model.state.preset}.json`;
      download(new Blob([`${JSON.stringify(wholeState(model), null, 2)}\n`], { type: 'application/json' }), name);
      note(`Saved the page's state as ${name}; Load state… restores it.`);
    });
    const file = $('state-file');
    file.addEventListener('change', () => {
      const [chosen] = file.files;
      // Cleared, so that choosing the same file again loads it again.
      file.value = '';
      if (chosen) this.loadState(chosen);
    });
  }

  /** Makes the saved state in `file` the page's and runs it, or says in the warning
   *  line why the file was not loaded (and then nothing changed). */
  async loadState(file) {
    const name = excerpt(file.name);
    const refuse = (why) => this.showWarning(`${name} was not loaded, and nothing changed: ${why}.`);
    if (file.size > MAX_FILE_BYTES) return refuse(`it holds ${file.size} bytes, and a saved state is at most ${MAX_FILE_BYTES}`);
    let value;
    try {
      value = JSON.parse(await file.text());
    } catch (err) {
      return refuse(`it is not JSON (${err.message ?? err})`);
    }
    const result = this.on.restore(value, 'student');
    if (result.errors) return refuse(listProblems(result.errors));
    this.model.loadedNote = `Loaded ${name}; Back returns to the scenario before.`;
    this.session.refresh();
  }

  /** Says what the link asked for that the page ignored, until it is dismissed or
   *  the reader changes something. */
  showLinkWarning() {
    const { ignored } = this.model.state;
    this.showWarning(ignored.length ? `Ignored unknown link parameters: ${ignored.join(', ')}` : null);
  }

  /** Shows `text` in the warning line until it is dismissed or the reader changes
   *  something; null hides the line. */
  showWarning(text) {
    $('link-warning-text').textContent = text ?? '';
    $('link-warning').hidden = text === null;
  }

  dismissLinkWarning() {
    $('link-warning').hidden = true;
  }

  /** Shows at the time window what is wrong with its texts; a window that cannot
   *  be read is dropped, so that the charts show the whole run. */
  checkWindow() {
    const from = $('t-from');
    const to = $('t-to');
    const problem = windowProblem(from.value.trim(), to.value.trim());
    const error = $('window-error');
    error.hidden = !problem;
    error.textContent = problem ? `Time window: ${problem}; the charts show the whole run.` : '';
    for (const input of [from, to]) {
      input.setAttribute('aria-invalid', String(Boolean(problem)));
      input.setAttribute('aria-describedby', error.id);
    }
    if (problem) this.model.state.window = null;
  }

  /** Takes the scenario from the URL again (after Back or Forward), keeping the pins. */
  restoreFromUrl() {
    this.showState(this.model.restoreFromUrl());
    this.session.refresh();
  }

  /** Shows the model's state after it was replaced (by Back, Forward or a saved
   *  state): the plant's field controls when `plantChanged`, else its presets, and
   *  the scheme boxes, the view, the time window and what the page ignored. */
  showState(plantChanged) {
    if (plantChanged) this.buildFieldControls();
    else this.fillPresets();
    this.limitControls();
    this.checkSchemeBoxes();
    this.showView();
    this.showLinkWarning();
  }

  /** Ticks the state's view and fills the time window's inputs with its window
   *  (after Back, Forward, a saved state or a lesson's step). */
  showView() {
    const { view, window } = this.model.state;
    for (const radio of document.querySelectorAll('input[name=view]')) radio.checked = radio.value === view;
    [$('t-from').value = '', $('t-to').value = ''] = window?.split(',') ?? [];
    this.checkWindow();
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
    document.body.classList.toggle('all-controls', open);
    $('controls').hidden = !controls && !locked && !open;
    $('scheme-toggles').hidden = !open && !(controls ?? []).includes('schemes');
    this.limitControls();
    this.showSections();
  }
}
