// The embed API: what the page tells the course page that frames it, and what that
// page may ask. Outgoing (to the parent, at the origin `origin=` names, or any):
// `els-playground:height` (and LMSs' `lti.frameResize`) whenever the content's
// height changes, `ready`, `run-started`, `run-finished` with the metrics, `state`
// in answer to `get-state`, and `error`. Incoming (from the parent only, and only
// from an allowed origin): `set` (fields, schemes, preset), `run` and `get-state`.
// Nothing received is evaluated or inserted as HTML; a malformed message gets an
// `error` event, never an exception. Documented in docs/embedding.md.

const PREFIX = 'els-playground:';

export class EmbedApi {
  /** Answers for `model` and `session`; a `set` of schemes ticks the boxes of
   *  `toolbar`. */
  constructor(model, session, toolbar) {
    this.model = model;
    this.session = session;
    this.toolbar = toolbar;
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
      this.emit('error', { message: 'a request is an object whose type is els-playground:set, els-playground:run or els-playground:get-state' });
      return;
    }
    const kind = data.type.slice(PREFIX.length);
    if (kind === 'set') this.applyRequest(data);
    else if (kind === 'run') this.session.refresh();
    else if (kind === 'get-state') this.emit('state', { id: data.id ?? null, ...this.session.snapshot() });
    else this.emit('error', { message: `unknown request ${JSON.stringify(data.type).slice(0, 80)}; use set, run or get-state` });
  }

  /** `set`: a preset, then fields ({ path: value }), then schemes ([names]); anything
   *  unknown is reported and the rest applied. */
  applyRequest({ preset, fields, schemes }) {
    const { model, session } = this;
    const { state } = model;
    const problems = [];
    if (preset !== undefined) {
      const known = model.entry().presets.some((p) => p.name === preset);
      if (known) {
        state.preset = preset;
        state.overrides = {};
      } else problems.push(`preset ${JSON.stringify(preset).slice(0, 60)} is not one of this plant's`);
    }
    if (fields !== undefined) {
      if (typeof fields !== 'object' || fields === null || Array.isArray(fields)) problems.push('fields must be an object of field paths and values');
      else {
        for (const [path, value] of Object.entries(fields)) {
          const spec = model.fieldByPath.get(path);
          if (!spec) {
            problems.push(`unknown field ${JSON.stringify(path).slice(0, 60)}`);
            continue;
          }
          const text = Array.isArray(value) ? value.map(String).join(',') : String(value);
          state.overrides[path] = text.slice(0, 200);
        }
      }
    }
    if (schemes !== undefined) {
      const names = model.schemes.map((s) => s.name);
      if (!Array.isArray(schemes)) problems.push('schemes must be a list of scheme names');
      else {
        const unknown = schemes.filter((s) => !names.includes(s));
        if (unknown.length) problems.push(`unknown scheme(s) ${unknown.map(String).join(', ').slice(0, 80)}`);
        state.schemes = names.filter((n) => schemes.includes(n));
        this.toolbar.checkSchemeBoxes();
      }
    }
    if (problems.length) this.emit('error', { message: problems.join('; ') });
    session.refresh();
    // A field the parent set that is not valid is reported by name too.
    const invalid = Object.entries(session.errors);
    if (invalid.length) this.emit('error', { message: invalid.map(([, m]) => m).join('; '), fields: invalid.map(([p]) => p) });
  }
}
