// A worker of the explorer's pools (the rate study's, the ensemble's, the map's
// and the claims': explorer.js PanelPool): runs one job's part at a time in its
// own instance of the explorer's WASM module (or of the n-link module, which has the
// explorer's code and the n-link arm's simulation, for that plant). A rate study's
// lines, an ensemble member's line and band signals (transferred bytes), a map cell
// and a claim's run leave as plain objects. An ensemble's members, a map's cells
// and the claims' runs are run through a handle that reads the job's scenario and
// definition (the claims' plan) once.
const text = (err) => String(err?.message ?? err);

/** The module's exports once the worker's instance is made (null if it failed). */
let ready = null;

async function instantiate({ module, nlink }) {
  try {
    const glue = await (nlink ? import('../pkg/els_nlink.js') : import('../pkg/els_explorer.js'));
    glue.initSync({ module });
    return glue;
  } catch (err) {
    self.postMessage({ type: 'failed', id: -1, message: `the explorer's simulator failed to start: ${text(err)}` });
    return null;
  }
}

/** The handle of the job in flight: { id, type, handle }. */
let job = null;

/** The handle for the job of `msg`, made by `make` when the job is new. */
function jobHandle(msg, make) {
  if (job?.id !== msg.id || job.type !== msg.type) {
    job?.handle.free();
    job = null; // so that a job whose handle cannot be made keeps no freed one
    job = { id: msg.id, type: msg.type, handle: make() };
  }
  return job.handle;
}

self.onmessage = async ({ data: msg }) => {
  if (msg.type === 'init') {
    ready = instantiate(msg);
    return;
  }
  const glue = await ready;
  if (!glue) return;
  const { rateStudy, EnsembleMembers, MapCells, ClaimPlan } = glue;
  const { id, scheme, scenario } = msg;
  if (msg.type === 'rates') {
    try {
      const started = performance.now();
      const lines = rateStudy(scenario, scheme, msg.from, msg.to);
      self.postMessage({ type: 'done', id, scheme, lines, ms: performance.now() - started });
    } catch (err) {
      self.postMessage({ type: 'failed', id, scheme, message: text(err) });
    }
    return;
  }
  if (msg.type === 'member') {
    try {
      const members = jobHandle(msg, () => new EnsembleMembers(scenario, msg.definition));
      const run = members.run(scheme, msg.k);
      self.postMessage({ type: 'done', id, scheme, k: msg.k, run }, [run.signals.buffer]);
    } catch (err) {
      self.postMessage({ type: 'failed', id, scheme, k: msg.k, message: text(err) });
    }
    return;
  }
  if (msg.type === 'claim-run') {
    try {
      const plan = jobHandle(msg, () => new ClaimPlan(msg.seeds));
      self.postMessage({ type: 'done', id, scheme, i: msg.i, ran: plan.run(msg.i) });
    } catch (err) {
      self.postMessage({ type: 'failed', id, scheme, i: msg.i, message: text(err) });
    }
    return;
  }
  if (msg.type === 'cell') {
    try {
      const cells = jobHandle(msg, () => new MapCells(scenario, msg.definition));
      self.postMessage({ type: 'done', id, c: msg.c, cell: cells.run(msg.c) });
    } catch (err) {
      self.postMessage({ type: 'failed', id, c: msg.c, message: text(err) });
    }
  }
};
