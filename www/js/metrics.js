// The metrics table: one column per scheme, the rows and their numbers as the
// WASM module formats them for each run (the CLI prints the same), with the
// paper's Table 1 numbers in brackets; after each scheme, a column per pin with
// the pinned run's numbers and their difference to the current run. Built with
// text nodes only.

/** "+9.4 %" for `pinned` against `current`, or the plain difference when the
 *  current value is 0. */
function difference(pinned, current) {
  if (pinned === current) return '±0';
  if (current === 0) return `${pinned > current ? '+' : ''}${Number((pinned - current).toPrecision(3))}`;
  const rel = ((pinned - current) / Math.abs(current)) * 100;
  const digits = Math.abs(rel) >= 10 ? 0 : 1;
  return `${rel > 0 ? '+' : ''}${rel.toFixed(digits)} %`;
}

function headCell(text, color, className) {
  const th = document.createElement('th');
  th.scope = 'col';
  th.textContent = text;
  th.style.setProperty('--scheme', color);
  th.className = className;
  return th;
}

/**
 * Fills `table` for `schemes`; `results` maps a scheme's name to its run, whose
 * `rows` are [{ label, cells: [{ text, values, paper }] }]; `pins` are
 * [{ label, results }] in the same form.
 */
export function renderMetrics(table, schemes, results, pins = []) {
  const head = document.createElement('thead');
  const hr = document.createElement('tr');
  const corner = document.createElement('th');
  corner.scope = 'col';
  corner.textContent = 'metric';
  hr.append(corner);
  // Each column: its heading, a run's rows, and the current run it is compared with
  // (if a pin). On a phone the table stacks, and each cell shows its column's name.
  const columns = [];
  for (const s of schemes) {
    hr.append(headCell(s.label, s.color, 'scheme-head'));
    columns.push({ label: s.label, run: results.get(s.name), against: null });
    for (const pin of pins) {
      const run = pin.results.get(s.name);
      if (!run) continue;
      const label = `${s.label}, ${pin.label}`;
      const th = headCell(label, s.color, 'scheme-head pinned');
      th.dataset.pinColumn = s.name;
      hr.append(th);
      columns.push({ label, run, against: results.get(s.name) ?? null });
    }
  }
  head.append(hr);
  const body = document.createElement('tbody');
  const withRows = schemes.find((s) => results.has(s.name));
  const labels = withRows ? results.get(withRows.name).rows.map((r) => r.label) : [];
  labels.forEach((label, k) => {
    const tr = document.createElement('tr');
    const th = document.createElement('th');
    th.scope = 'row';
    th.textContent = label;
    tr.append(th);
    for (const { label: column, run, against } of columns) {
      const td = document.createElement('td');
      td.dataset.label = column;
      const cell = run?.rows[k]?.cells[0];
      const value = document.createElement('span');
      value.className = 'value';
      value.textContent = cell ? cell.text : '…';
      td.append(value);
      if (cell?.paper) {
        const small = document.createElement('span');
        small.className = 'paper';
        small.textContent = ` [${cell.paper}]`;
        td.append(small);
      }
      const now = against?.rows[k]?.cells[0];
      if (cell && now && cell.values.length && cell.values.length === now.values.length) {
        const delta = document.createElement('span');
        delta.className = 'delta';
        delta.textContent = ` (${cell.values.map((v, i) => difference(v, now.values[i])).join(', ')})`;
        td.append(delta);
      }
      tr.append(td);
    }
    body.append(tr);
  });
  table.replaceChildren(head, body);
}
