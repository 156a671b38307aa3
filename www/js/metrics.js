// The metrics table: one column per scheme, the rows and their numbers as the
// WASM module formats them for each run (the CLI prints the same), with the
// paper's Table 1 numbers in brackets. Built with text nodes only.

/**
 * Fills `table` for `schemes`; `results` maps a scheme's name to its run, whose
 * `rows` are [{ label, cells: [{ text, paper }] }].
 */
export function renderMetrics(table, schemes, results) {
  const head = document.createElement('thead');
  const hr = document.createElement('tr');
  const corner = document.createElement('th');
  corner.scope = 'col';
  corner.textContent = 'metric';
  hr.append(corner);
  for (const s of schemes) {
    const th = document.createElement('th');
    th.scope = 'col';
    th.textContent = s.label;
    th.style.setProperty('--scheme', s.color);
    th.className = 'scheme-head';
    hr.append(th);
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
    for (const s of schemes) {
      const td = document.createElement('td');
      const cell = results.get(s.name)?.rows[k]?.cells[0];
      td.textContent = cell ? cell.text : '…';
      if (cell?.paper) {
        const small = document.createElement('span');
        small.className = 'paper';
        small.textContent = ` [${cell.paper}]`;
        td.append(small);
      }
      tr.append(td);
    }
    body.append(tr);
  });
  table.replaceChildren(head, body);
}
