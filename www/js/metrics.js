// The metrics table: every metric of model spec §6, one column per scheme, the
// paper's Table 1 numbers beside ours. Built with text nodes only.

const num = (v) => {
  if (v === null || v === undefined) return '–';
  if (typeof v === 'boolean') return v ? 'yes' : 'no';
  if (v === 0) return '0';
  const a = Math.abs(v);
  return a >= 1e4 || a < 1e-3 ? v.toExponential(3) : v.toPrecision(4);
};

const ROWS = [
  ['Status', (m) => m.status],
  ['t_end [s]', (m) => num(m.t_end)],
  ['IAE e1,1 [rad·s]', (m) => num(m.iae[0]), (p) => p.iae[0]],
  ['IAE e1,2 [rad·s]', (m) => num(m.iae[1]), (p) => p.iae[1]],
  ['MIAC τ1 [N·m]', (m) => num(m.miac[0]), (p) => p.miac[0]],
  ['MIAC τ2 [N·m]', (m) => num(m.miac[1]), (p) => p.miac[1]],
  ['max |e1,1|, |e1,2| [rad]', (m) => `${num(m.max_abs_e[0])}, ${num(m.max_abs_e[1])}`],
  ['max |q1|, |q2| [rad]', (m) => `${num(m.max_abs_q[0])}, ${num(m.max_abs_q[1])}`],
  ['margin κ_c − max|q| [rad]', (m) => `${num(m.margin[0])}, ${num(m.margin[1])}`],
  ['constraint held', (m) => num(m.constraint_held)],
  ['settling time (|e1| < 0.02) [s]', (m) => `${num(m.settling_time[0])}, ${num(m.settling_time[1])}`],
  ['chattering [N·m/s]', (m) => `${num(m.chattering[0])}, ${num(m.chattering[1])}`],
  ['saturated fraction', (m) => `${num(m.saturation_fraction[0])}, ${num(m.saturation_fraction[1])}`],
  ['Θ̂ final / peak', (m) => (m.theta_hat_final === null ? `‖Ŵ‖ ${num(m.weight_norm_final)} / ${num(m.weight_norm_peak)}` : `${num(m.theta_hat_final)} / ${num(m.theta_hat_peak)}`)],
  ['ζ final', (m) => num(m.zeta_final)],
  ['peak |N(ζ)|', (m) => num(m.n_zeta_peak)],
  ['integrator, step [s] · steps', (m) => `${m.stats.integrator} ${num(m.stats.dt)} · ${m.stats.steps}`],
];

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
  for (const [label, ours, paper] of ROWS) {
    const tr = document.createElement('tr');
    const th = document.createElement('th');
    th.scope = 'row';
    th.textContent = label;
    tr.append(th);
    for (const s of schemes) {
      const td = document.createElement('td');
      const m = results.get(s.name)?.metrics;
      td.textContent = m ? ours(m) : '…';
      if (m && paper && s.paper) {
        const small = document.createElement('span');
        small.className = 'paper';
        small.textContent = ` [${paper(s.paper)}]`;
        td.append(small);
      }
      tr.append(td);
    }
    body.append(tr);
  }
  table.replaceChildren(head, body);
}
