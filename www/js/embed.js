// The embed API: what the page tells the course page that frames it, and what that
// page may ask. Outgoing (to the parent, at the origin `origin=` names, or any):
// `els-playground:height` (and LMSs' `lti.frameResize`) whenever the content's
// height changes, `ready`, `run-started`, `run-finished` with the metrics, `state`
// in answer to `get-state` (with `saved`, the page's saved state: saved-state.js),
// `state-restored` once a `set-state` is applied, and `error` (a request it could
// not follow, or a field whose invalid value the page shows). Incoming (from the
// parent only, and only from an allowed origin): `set` (fields, schemes, preset),
// `set-state` (a whole saved state; the locked fields keep their values), `run` and
// `get-state`; `set`, `set-state` and `run` take effect on the next animation
// frame, so a burst of them is one run of the last state. Nothing received is
// evaluated or inserted as HTML; a malformed message gets an `error` event, never
// an exception. Documented in docs/embedding.md.
import { listProblems, wholeState } from './saved-state.js';

const PREFIX = 'els-playground:';
const REQUESTS = 'set, set-state, run or get-state';

export class EmbedApi {
  /** Answers for `model` and `session`; a `set` of schemes ticks the boxes of
   *  `toolbar`, and `restore(value, by)` makes a saved state the page's (the
   *  page's restore: { errors } when it refuses it, else { kept }). */
  constructor(model, session, toolbar, restore) {
    this.model = model;
    this.session = session;
    this.toolbar = toolbar;
    this.restore = restore;
  }

  build() {
    this.framed = window.parent !== window;
    if (!this.framed) return;
    const allowed = this.model.state.origins;
    this.parentOrigin = allowed?.length === 1 ? allowed[0] : '*';
    // The content's height, which shrinks as well as grows (the document's scroll
    // height never falls below the iframe's own).
    const height = () => {
      const h = Math.ceil(document.body.getBoundingClientRect().height);
      this.emit('height', { height: h });
      this.postToParent(JSON.stringify({ subject: 'lti.frameResize', height: h }));
    };
    new ResizeObserver(height).observe(document.body);
    height();
    window.addEventListener('message', (e) => {
      if (e.source !== window.parent) return;
      if (allowed && !allowed.includes(e.origin)) {
        this.emit('error', { message: `messages from ${e.origin} are not accepted: origin= allows ${allowed.join(', ')}` }, e.origin);
        return;
      }
      const data = e.data;
      // LMS messages (strings) and our own events echoed back are not requests.
      if (typeof data === 'string' || data?.type === `${PREFIX}height`) return;
      try {
        this.onRequest(data);
      } catch (err) {
        this.emit('error', { message: `the request could not be handled: ${err.message ?? err}` });
      }
    });
    this.emit('ready', { plant: this.model.plant.name, preset: this.model.state.preset, fields: this.model.fields.map((f) => f.path) });
  }

  postToParent(message, origin = this.parentOrigin) {
    if (this.framed) window.parent.postMessage(message, origin);
  }

  /** Posts the event `name` with `data` to the parent. */
  emit(name, data = {}, origin) {
    this.postToParent({ type: PREFIX + name, ...data }, origin);
  }

  onRequest(data) {
    if (typeof data !== 'object' || data === null || typeof data.type !== 'string' || !data.type.startsWith(PREFIX)) {
      this.emit('error', { message: `a request is an object whose type is els-playground: and one of ${REQUESTS}` });
      return;
    }
    const kind = data.type.slice(PREFIX.length);
    if (kind === 'set') this.applyRequest(data);
    else if (kind === 'set-state') this.restoreRequest(data);
    else if (kind === 'run') this.schedule(true);
    else if (kind === 'get-state') {
      // A change still waiting for its frame is taken first, so the answer is current.
      this.flush();
      this.emit('state', { id: data.id ?? null, ...this.session.snapshot(), saved: wholeState(this.model) });
    } else this.emit('error', { message: `unknown request ${JSON.stringify(data.type).slice(0, 80)}; use ${REQUESTS}` });
  }

  /** Runs the scenario (when `run`) and posts the requests' errors on the next
   *  animation frame: a burst of requests is one refresh, of the state the last of
   *  them left, and one event per distinct error. */
  schedule(run) {
    this.dirty ||= run;
    this.frame ??= requestAnimationFrame(() => this.flush());
  }

  /** A request's `message` that could not be followed, posted with the next frame
   *  with `details` (`field`: the path of the field it is about; `id` and
   *  `errors` of a set-state), and the number of requests it stands for when more
   *  than one. */
  refuse(message, details = {}) {
    this.refusals ??= new Map();
    const key = JSON.stringify([message, details.id ?? null, details.field ?? null]);
    const event = this.refusals.get(key) ?? { ...details, message, count: 0 };
    event.count += 1;
    this.refusals.set(key, event);
    this.schedule(false);
  }

  /** Takes what waits for its frame now: the refusals are posted, the state the
   *  requests left is run, and each set-state applied is answered. */
  flush() {
    if (this.frame === undefined || this.frame === null) return;
    cancelAnimationFrame(this.frame);
    this.frame = null;
    for (const { count, ...event } of this.refusals?.values() ?? []) this.emit('error', count > 1 ? { ...event, count } : event);
    this.refusals = null;
    if (this.dirty) {
      this.dirty = false;
      this.toolbar.checkSchemeBoxes();
      this.session.refresh();
    }
    for (const id of this.restored ?? []) this.emit('state-restored', { id, saved: wholeState(this.model) });
    this.restored = null;
  }

  /** `set-state`: the saved state `state` becomes the page's, refused whole (an
   *  `error` event listing the problems, with the request's `id`) when any part of
   *  it is unknown or invalid; a locked field keeps its value, reported as `set`
   *  reports it. Answered with `state-restored` once applied. */
  restoreRequest({ state, id = null }) {
    const result = this.restore(state, 'course');
    if (result.errors) {
      this.refuse(`the set-state request was refused, and nothing changed: ${listProblems(result.errors)}`, { id, errors: result.errors });
      return;
    }
    const texts = this.model.texts();
    for (const path of result.kept) this.refuse(this.lockedText(path, texts), { field: path });
    (this.restored ??= []).push(id);
    this.schedule(true);
  }

  /** "κ_c, output bound is locked (locked=): it keeps 1.5,1.5", for the field at `path`. */
  lockedText(path, texts = this.model.texts()) {
    return `${this.model.fieldByPath.get(path).label} is locked (locked=): it keeps ${texts[path]}`;
  }

  /** An `error` event for each field whose invalid value the page now shows (once
   *  per message); `errors` maps field paths to the messages shown. */
  reportInvalid(errors) {
    const reported = this.reported ?? new Map();
    this.reported = new Map(Object.entries(errors));
    for (const [field, message] of this.reported) {
      if (reported.get(field) !== message) this.emit('error', { field, message });
    }
  }

  /** `set`: a preset, then fields ({ path: value }), then schemes ([names]),
   *  refused whole (nothing applied or run) when one of them is not of its form;
   *  unknown names and locked fields are reported and the rest applied. What the
   *  course page may change the scenario model says (`mayChange`). */
  applyRequest({ preset, fields, schemes }) {
    const { model } = this;
    const { state } = model;
    const form = [];
    if (preset !== undefined && typeof preset !== 'string') form.push('preset must be the name of a preset');
    if (fields !== undefined && (typeof fields !== 'object' || fields === null || ![Object.prototype, null].includes(Object.getPrototypeOf(fields)))) {
      form.push('fields must be an object of field paths and values, such as { "direct.k": 5 }');
    }
    if (schemes !== undefined && (!Array.isArray(schemes) || schemes.some((s) => typeof s !== 'string'))) form.push('schemes must be a list of scheme names');
    if (form.length) {
      this.refuse(`the set request was refused: ${form.join('; ')}`);
      return;
    }
    const problems = [];
    let changed = false;
    if (preset !== undefined) {
      if (model.entry().presets.some((p) => p.name === preset)) {
        // Every field the course page locked keeps its value.
        state.overrides = model.hold(preset, {}, 'course').overrides;
        state.preset = preset;
        changed = true;
      } else problems.push(`preset ${JSON.stringify(preset).slice(0, 60)} is not one of this plant's`);
    }
    for (const [path, value] of Object.entries(fields ?? {})) {
      const spec = model.fieldByPath.get(path);
      if (!spec) problems.push(`unknown field ${JSON.stringify(path).slice(0, 60)}`);
      else if (!model.mayChange(path, 'course')) this.refuse(this.lockedText(path), { field: path });
      else {
        const text = Array.isArray(value) ? value.map(String).join(',') : String(value);
        state.overrides[path] = text.slice(0, 200);
        // Set again, an invalid value is reported again.
        this.reported?.delete(path);
        changed = true;
      }
    }
    if (schemes !== undefined) {
      const names = model.schemes.map((s) => s.name);
      const unknown = schemes.filter((s) => !names.includes(s));
      if (unknown.length) problems.push(`unknown scheme(s) ${unknown.join(', ').slice(0, 80)}`);
      state.schemes = names.filter((n) => schemes.includes(n));
      changed = true;
    }
    if (problems.length) this.refuse(problems.join('; '));
    if (changed) this.schedule(true);
  }
}
