// What the rate study, the robustness panel, the map and the claims share: a
// worker pool each (so the main runs, a rate study, an ensemble, a map and a check
// of the claims never cancel each other) on the explorer's module, the reading of their form's numbers, and the
// definition text a permalink keeps.
import { Runner, RunnersByPlant } from './runner.js';

/** The explorer's worker script. */
const WORKER = new URL('./explore-worker.js', import.meta.url);

/** A worker pool of its own for one panel, made on first use. */
export class PanelPool {
  /** Workers instantiate `module` (the explorer's compiled module), or for a
   *  scenario that `needsNlink` the one `nlinkModule()` resolves to; the pool has as
   *  many as `size`. */
  constructor(module, size, nlinkModule, needsNlink) {
    Object.assign(this, { module, size, nlinkModule, needsNlink });
  }

  /** The pool, made now if it is not yet. */
  runner() {
    const nlink = () => this.nlinkModule().then((m) => new Runner(m, this.size, WORKER, { nlink: true }));
    this.made ??= new RunnersByPlant(new Runner(this.module, this.size, WORKER), nlink, this.needsNlink);
    return this.made;
  }

  /** Stops the pool's job in flight, if any. */
  cancel() {
    this.made?.cancel();
  }
}

/**
 * Reads the number in `text` for the field `label`: a finite number from `min` to
 * `max` (whole when `integer`); { value } or { error } naming the field and the
 * allowed range.
 */
export function readNumber(text, label, { min, max, integer = false, unit = '' }) {
  const t = String(text).trim();
  const v = /^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$/.test(t) ? Number(t) : NaN;
  const range = `${integer ? 'a whole number ' : ''}from ${min} to ${max}${unit ? ' ' + unit : ''}`;
  if (!Number.isFinite(v)) return { error: `${label}: "${t}" is not a number; must be ${range}` };
  if (v < min || v > max || (integer && !Number.isInteger(v))) return { error: `${label} = ${t}: must be ${range}` };
  return { value: v };
}

/** A definition's permalink text, `key=value` parts joined by `;` (a key may repeat). */
export function writeDefinition(parts) {
  return parts.map(([k, v]) => `${k}=${v}`).join(';');
}

/** The [key, value] parts of a definition's permalink text. */
export function readDefinition(text) {
  return String(text ?? '').split(';').filter(Boolean).map((part) => {
    const at = part.indexOf('=');
    return at < 0 ? [part, ''] : [part.slice(0, at), part.slice(at + 1)];
  });
}

/** A button that runs `action`. */
export function button(text, action, title) {
  const b = document.createElement('button');
  b.type = 'button';
  b.textContent = text;
  if (title) b.title = title;
  b.addEventListener('click', action);
  return b;
}
