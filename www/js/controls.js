// The scenario controls, built from the field metadata the WASM module gives
// (label, unit, kind, range, default), never from a copy of the defaults.
import { MAX_PARAM, excerpt } from './state.js';

/** Least and most width of a number's input, in characters: it widens to show its
 *  whole value (a vessel's -2.256194490192345), up to the most. */
const INPUT_CHARS = [3, 22];
const fitInput = (input) => { input.size = Math.min(INPUT_CHARS[1], Math.max(INPUT_CHARS[0], input.value.length + 1)); };

function describeLimit(limit, below) {
  if (!limit) return '';
  const strict = limit.kind === 'exclusive';
  return `${below ? (strict ? '>' : '≥') : (strict ? '<' : '≤')} ${limit.value}`;
}

/** "must be > 0 and ≤ 100 kg", from a field's metadata. */
export function rangeText(spec) {
  const parts = [describeLimit(spec.min, true), describeLimit(spec.max, false)].filter(Boolean);
  const whole = spec.kind === 'integer' ? 'a whole number ' : '';
  return `must be ${whole}${parts.join(' and ')}${spec.unit ? ' ' + spec.unit : ''}`;
}

function inRange(spec, v) {
  const lo = !spec.min || (spec.min.kind === 'exclusive' ? v > spec.min.value : v >= spec.min.value);
  const hi = !spec.max || (spec.max.kind === 'exclusive' ? v < spec.max.value : v <= spec.max.value);
  return lo && hi && (spec.kind !== 'integer' || Number.isInteger(v));
}

function choices(spec) {
  return typeof spec.kind === 'object' ? spec.kind.choice : null;
}

/** The text a value takes in an input and in a permalink. */
export function fieldText(spec, value) {
  if (spec.per_joint) return value.map(String).join(',');
  return String(value);
}

function parseNumber(spec, text, name) {
  const t = text.trim();
  if (!/^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$/.test(t)) return { error: `${name}: "${excerpt(t)}" is not a number` };
  const v = Number(t);
  if (!Number.isFinite(v) || !inRange(spec, v)) return { error: `${name} = ${excerpt(t)}: ${rangeText(spec)}` };
  return { value: v };
}

/** Parses a field's text into its value, or says what is wrong with it, naming the
 *  field by its label; a per-DOF field takes one value per degree of freedom of
 *  `dofs` ([{ name }]). */
export function parseField(spec, text, dofs) {
  const options = choices(spec);
  if (options) return options.includes(text) ? { value: text } : { error: `${spec.label}: choose one of ${options.join(', ')}` };
  if (spec.kind === 'bool') {
    if (text === 'true' || text === 'false') return { value: text === 'true' };
    return { error: `${spec.label}: must be true or false` };
  }
  if (spec.per_joint) {
    const parts = String(text).split(',');
    if (parts.length !== dofs.length) return { error: `${spec.label}: needs ${dofs.length} values, one per degree of freedom` };
    const values = [];
    for (let i = 0; i < dofs.length; i++) {
      const r = parseNumber(spec, parts[i], `${spec.label} (${dofs[i].name})`);
      if (r.error) return r;
      values.push(r.value);
    }
    return { value: values };
  }
  return parseNumber(spec, String(text), spec.label);
}

/** `message` with every dotted field path of `fields` in it (as the module names
 *  them, `task.kappa_c[1]` for an element) replaced by the field's label. */
export function withLabels(message, fields, dofs) {
  const byPath = new Map(fields.map((f) => [f.path, f]));
  return message.replace(/\b([a-z_]+\.[A-Za-z_0-9]+)(?:\[(\d+)\])?/g, (whole, path, i) => {
    const f = byPath.get(path);
    if (!f) return whole;
    return i === undefined ? `“${f.label}”` : `“${f.label}” (${dofs[Number(i)]?.name ?? `element ${i}`})`;
  });
}

function element(tag, props = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(props)) {
    if (k === 'class') e.className = v;
    else if (k === 'text') e.textContent = v;
    else e.setAttribute(k, v);
  }
  e.append(...children);
  return e;
}

const idOf = (path, i = '') => `f-${path.replace(/[^a-z0-9]/gi, '-')}${i === '' ? '' : '-' + i}`;

/**
 * Builds the grouped controls into `container` for a plant whose degrees of freedom
 * are `dofs` ([{ name }]); `source` names where the defaults come from ("paper").
 * `onEdit(path, text)` is called on every edit, with text null for a reset to the
 * preset's value. Returns
 * { show(values, errors), only(paths) }.
 */
export function buildControls(container, fields, dofs, onEdit, source) {
  container.replaceChildren();
  const groups = new Map();
  const rows = new Map();
  for (const spec of fields) {
    if (!groups.has(spec.group)) {
      const details = element('details', { class: 'group' }, element('summary', { text: spec.group }));
      details.open = spec.open;
      groups.set(spec.group, details);
      container.append(details);
    }
    const row = element('div', { class: 'field', 'data-path': spec.path });
    const label = element('label', { for: idOf(spec.path, spec.per_joint ? 0 : '') }, spec.label);
    if (spec.unit) label.append(' ', element('span', { class: 'unit', text: `[${spec.unit}]` }));
    const inputs = element('div', { class: 'inputs' });
    const options = choices(spec);
    const controls = [];
    const emit = () => {
      let text;
      if (options) text = controls[0].value;
      else if (spec.kind === 'bool') text = String(controls[0].checked);
      else text = controls.map((c) => c.value).join(',');
      // Cut as a link's value is: a pasted page of digits is not a value.
      onEdit(spec.path, text.slice(0, MAX_PARAM));
    };
    if (options) {
      const select = element('select', { id: idOf(spec.path) });
      for (const o of options) select.append(element('option', { value: o, text: o }));
      select.addEventListener('change', emit);
      controls.push(select);
    } else if (spec.kind === 'bool') {
      const box = element('input', { type: 'checkbox', id: idOf(spec.path) });
      box.addEventListener('change', emit);
      controls.push(box);
    } else {
      for (let i = 0; i < (spec.per_joint ? dofs.length : 1); i++) {
        const input = element('input', {
          type: 'text',
          inputmode: 'decimal',
          autocomplete: 'off',
          spellcheck: 'false',
          maxlength: MAX_PARAM,
          id: idOf(spec.path, spec.per_joint ? i : ''),
          'aria-label': spec.per_joint ? `${spec.label}, ${dofs[i].name}` : spec.label,
        });
        input.addEventListener('input', () => {
          fitInput(input);
          emit();
        });
        controls.push(input);
      }
    }
    inputs.append(...controls);
    const reset = element('button', { type: 'button', class: 'reset' }, '↺');
    reset.addEventListener('click', () => onEdit(spec.path, null));
    inputs.append(reset);
    const range = spec.min || spec.max ? ` · ${rangeText(spec)}` : '';
    const hint = element('small', { class: 'hint', text: `${source}: ${spec.default_text}${range}` });
    const error = element('p', { class: 'error', id: idOf(spec.path) + '-error' });
    error.hidden = true;
    for (const c of controls) c.setAttribute('aria-describedby', error.id);
    row.append(label, inputs, hint, error);
    groups.get(spec.group).append(row);
    rows.set(spec.path, { spec, row, controls, error, reset });
  }

  return {
    /** Shows `texts` (path → text) in the inputs and `errors` (path → message);
     *  each ↺ says the preset's value (`presetTexts`) it returns to. */
    show(texts, errors, presetTexts, presetName) {
      for (const [path, { spec, controls, error, row, reset }] of rows) {
        const back = `Reset ${spec.label} to the value of the preset ${presetName}: ${presetTexts[path]}`;
        reset.title = back;
        reset.setAttribute('aria-label', back);
        const text = texts[path];
        if (text !== undefined) {
          if (choices(spec)) controls[0].value = text;
          else if (spec.kind === 'bool') controls[0].checked = text === 'true';
          else {
            const parts = spec.per_joint ? String(text).split(',') : [String(text)];
            controls.forEach((c, i) => {
              if (document.activeElement !== c && c.value !== (parts[i] ?? '')) c.value = parts[i] ?? '';
              fitInput(c);
            });
          }
        }
        const message = errors[path];
        error.hidden = !message;
        error.textContent = message ?? '';
        row.classList.toggle('invalid', Boolean(message));
        for (const c of controls) c.setAttribute('aria-invalid', String(Boolean(message)));
      }
    },
    /** Makes the fields at `paths` read-only: set by the page that embeds this one. */
    lock(paths) {
      for (const [path, { controls, reset, row }] of rows) {
        const fixed = paths.includes(path);
        for (const c of controls) c.disabled = fixed;
        reset.hidden = fixed;
        row.classList.toggle('locked', fixed);
        row.title = fixed ? 'Set by the course page' : '';
      }
    },
    /** Limits the visible fields to `paths` (null: all). */
    only(paths) {
      for (const [path, { row }] of rows) row.hidden = paths !== null && !paths.includes(path);
      for (const details of groups.values()) {
        details.hidden = paths !== null && ![...details.querySelectorAll('.field')].some((r) => !r.hidden);
        if (paths !== null) details.open = true;
      }
    },
  };
}
