// A simulation worker: runs one scheme at a time in its own WASM instance, so the
// page never waits on a simulation. Traces leave as transferred Float64Arrays.
import { initSync, runScheme } from '../pkg/els_playground.js';

const text = (err) => String(err?.message ?? err);

self.onmessage = ({ data: msg }) => {
  if (msg.type === 'init') {
    try {
      initSync({ module: msg.module });
    } catch (err) {
      self.postMessage({ type: 'failed', id: -1, message: `the simulator failed to start: ${text(err)}` });
    }
    return;
  }
  if (msg.type !== 'run') return;
  const { id, scheme, scenario } = msg;
  try {
    let reported = 0;
    const progress = (fraction) => {
      if (fraction - reported >= 0.02) {
        reported = fraction;
        self.postMessage({ type: 'progress', id, scheme, fraction });
      }
    };
    const started = performance.now();
    const result = runScheme(scenario, scheme, progress);
    const metrics = result.metrics();
    const rows = result.metricRows();
    const columns = result.columns();
    result.free();
    const ms = performance.now() - started;
    self.postMessage({ type: 'done', id, scheme, metrics, rows, columns, ms }, Object.values(columns).map((a) => a.buffer));
  } catch (err) {
    self.postMessage({ type: 'failed', id, scheme, message: text(err) });
  }
};
