// A simulation worker of the main runs: runs one scheme at a time in its own
// instance of the first screen's WASM module (or of the n-link module, for the
// plant only that module simulates), so the page never waits on a
// simulation. Traces leave as transferred Float64Arrays. (The rate study's, the
// ensembles' and the maps' jobs run in explore-worker.js, on the explorer's module.)
const text = (err) => String(err?.message ?? err);

/** The module's runScheme once the worker's instance is made. */
let ready = null;

async function instantiate({ module, nlink }) {
  try {
    const glue = await (nlink ? import('../pkg/els_nlink.js') : import('../pkg/els_playground.js'));
    glue.initSync({ module });
    return glue.runScheme;
  } catch (err) {
    self.postMessage({ type: 'failed', id: -1, message: `the simulator failed to start: ${text(err)}` });
    return null;
  }
}

self.onmessage = async ({ data: msg }) => {
  if (msg.type === 'init') {
    ready = instantiate(msg);
    return;
  }
  if (msg.type !== 'run') return;
  const runScheme = await ready;
  if (!runScheme) return;
  const { id, scheme, scenario } = msg;
  try {
    let reported = 0;
    const progress = (fraction) => {
      if (fraction - reported >= 0.02) {
        reported = fraction;
        self.postMessage({ type: 'progress', id, scheme, fraction });
      }
    };
    // The run hands over its new rows every 1/80 of the horizon; they are posted
    // every 1/40 of it or every 30 ms of computing, whichever comes first.
    const points = Math.round(scenario.sim.t_f / scenario.sim.out_dt) + 1;
    const flushRows = Math.max(1, Math.ceil(points / 40));
    let pending = null;
    let lastPost = performance.now();
    const post = () => {
      const columns = Object.fromEntries(Object.entries(pending.columns).map(([name, parts]) => {
        const all = new Float64Array(parts.reduce((n, a) => n + a.length, 0));
        let k = 0;
        for (const a of parts) { all.set(a, k); k += a.length; }
        return [name, all];
      }));
      self.postMessage({ type: 'chunk', id, scheme, from: pending.from, columns }, Object.values(columns).map((a) => a.buffer));
      pending = null;
      lastPost = performance.now();
    };
    const chunk = (rows, from) => {
      if (!pending) pending = { from, rows: 0, columns: Object.fromEntries(Object.keys(rows).map((k) => [k, []])) };
      for (const [name, values] of Object.entries(rows)) pending.columns[name].push(values);
      pending.rows += rows.t.length;
      if (pending.rows >= flushRows || performance.now() - lastPost >= 30) post();
    };
    const started = performance.now();
    const result = runScheme(scenario, scheme, progress, chunk, Math.max(1, Math.floor(points / 80)));
    const metrics = result.metrics();
    const end = result.end();
    const rows = result.metricRows();
    const columns = result.columns();
    result.free();
    const ms = performance.now() - started;
    self.postMessage({ type: 'done', id, scheme, metrics, end, rows, columns, ms }, Object.values(columns).map((a) => a.buffer));
  } catch (err) {
    self.postMessage({ type: 'failed', id, scheme, message: text(err) });
  }
};
