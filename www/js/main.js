// The playground page's shell: loads the WASM module, builds the parts and wires
// what flows between them. Each part is a module that imports what it uses and is
// handed the parts it talks to: the scenario model (model.js: catalog, state,
// permalink), the run session (session.js: runs, reuse, workers), the controls
// (toolbar.js), the run view (view.js: charts, metrics, animation, exports) with
// the pins (pins.js), the rate study (rates.js), the explorer's ensemble and map
// panels (robustness.js, maps.js) and the embed API (embed.js). A new panel is one
// module plus its markup, built and wired here. Nothing from the URL, a file or a
// run is ever inserted as HTML.
import init from '../pkg/els_playground.js';
import { $, fatal } from './dom.js';
import { Runner } from './runner.js';
import { ScenarioModel } from './model.js';
import { RunSession } from './session.js';
import { Toolbar } from './toolbar.js';
import { Pins } from './pins.js';
import { RunView } from './view.js';
import { RateStudy } from './rates.js';
import { PanelPool } from './explorer.js';
import { EnsemblePanel } from './robustness.js';
import { MapPanel } from './maps.js';
import { EmbedApi } from './embed.js';

async function loadModule() {
  const url = new URL('../pkg/els_playground_bg.wasm', import.meta.url);
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url.pathname} answered ${response.status}`);
  try {
    return await WebAssembly.compileStreaming(response.clone());
  } catch {
    return WebAssembly.compile(await response.arrayBuffer()); // a host without the wasm MIME type
  }
}

/** Builds the page's parts on the compiled `module`, wires them and runs the scenario. */
function start(module) {
  const model = new ScenarioModel();
  const runner = new Runner(module, Math.min(navigator.hardwareConcurrency || 2, 5));
  // A link's ensemble and map run once the first runs are done.
  let linked = null;
  const session = new RunSession(model, runner, {
    inputs: (errors) => {
      toolbar.showInputs(errors);
      embed.reportInvalid(errors);
    },
    invalid: () => pins.render(),
    scenario: (scenario) => ensemble.checkScenario(scenario),
    charts: (fresh) => (fresh ? pins.showAll() : pins.relabel()),
    started: (schemes) => {
      embed.emit('run-started', { schemes });
      pins.render();
    },
    redraw: () => view.draw(),
    finished: async () => {
      const { metrics, statuses } = session.snapshot();
      embed.emit('run-finished', { metrics, statuses });
      pins.render();
      await pins.simulate();
      pins.render();
      // The ensemble and the map a permalink defined run once.
      if (!session.done || !linked) return;
      const { ensemble: runEnsemble, map: runMap } = linked;
      linked = null;
      if (runEnsemble) ensemble.run();
      if (runMap) map.run();
    },
  });
  const pins = new Pins(model, session, () => view.draw());
  const view = new RunView(model, session, pins, () => {
    rates.showReport();
    map.draw();
  });
  const toolbar = new Toolbar(model, session, {
    plantShown: (plant) => view.player.showPlant(plant),
    plantChanged: () => map.plantChanged(),
    view: () => view.draw(),
  });
  const rates = new RateStudy(session);
  // The ensemble and the map have a worker pool each, so that the main runs, an
  // ensemble and a map never cancel each other.
  const ensemble = new EnsemblePanel(model, session, new PanelPool(module, runner.size), () => view.draw());
  const map = new MapPanel(model, session, new PanelPool(module, runner.size));
  const embed = new EmbedApi(model, session, toolbar);

  toolbar.build();
  toolbar.buildSchemeToggles();
  toolbar.buildFieldControls();
  toolbar.applyEmbed();
  view.player.build();
  pins.build();
  rates.build();
  ensemble.build();
  map.build();
  linked = { ensemble: Boolean(model.state.ensemble), map: Boolean(model.state.map) };
  embed.build();
  session.refresh();
  new ResizeObserver(() => view.onResize()).observe($('plots'));
}

async function boot() {
  let module;
  try {
    module = await loadModule();
    await init({ module_or_path: module });
  } catch (err) {
    fatal(`The simulator (WebAssembly) failed to load: ${err.message ?? err}. Serve the page over http(s) with its pkg/ folder (npm start).`);
    return;
  }
  try {
    start(module);
  } catch (err) {
    fatal(`The playground failed to start: ${err.message ?? err}`);
  }
}

window.addEventListener('error', (e) => fatal(`Unexpected error: ${e.message}`));
window.addEventListener('unhandledrejection', (e) => fatal(`Unexpected error: ${e.reason?.message ?? e.reason}`));
boot();
