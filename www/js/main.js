// The playground page's shell: loads the WASM module, builds the parts and wires
// what flows between them. Each part is a module that imports what it uses and is
// handed the parts it talks to: the scenario model (model.js: catalog, state,
// permalink), the run session (session.js: runs, reuse, workers), the controls
// (toolbar.js), the run view (view.js: charts, metrics, animation, exports) with
// the pins (pins.js), the rate study (rates.js), the explorer's ensemble, map and
// claims panels (robustness.js, maps.js, claims.js), the embed API (embed.js) and
// the lesson mode (lesson.js, when the URL names a lesson); a saved state
// (saved-state.js), from a file or the embed API, is restored through `restore`.
// A new panel is one module plus its markup, built and wired here. Nothing from
// the URL, a file or a run is ever inserted as HTML.
//
// The rate study and the explorer are not part of the first screen: their scripts
// and the explorer's WASM module (els_explorer: the first screen's module,
// els_playground, leaves out their code) are loaded once the default charts are
// drawn (when the page is idle, or at once when their section scrolls near), or at
// start when a permalink asks for an ensemble or a map (see LazyPanel, explorer()).
import init from '../pkg/els_playground.js';
import { $, fatal, nextTask } from './dom.js';
import { Runner, RunnersByPlant } from './runner.js';
import { ScenarioModel } from './model.js';
import { RunSession } from './session.js';
import { Toolbar } from './toolbar.js';
import { Pins } from './pins.js';
import { RunView } from './view.js';
import { EmbedApi } from './embed.js';
import { LessonPanel } from './lesson.js';

/** How close to the viewport a lazy panel's section may come before its script is
 *  imported, and how long an idle page may wait before importing it anyway. */
const NEAR = '600px';
const IDLE_MS = 2000;
/** Runs `call` when the page is idle (Safari has no requestIdleCallback: soon). */
const whenIdle = (call) => (window.requestIdleCallback ? requestIdleCallback(call, { timeout: IDLE_MS }) : setTimeout(call, 0));

/**
 * A panel whose script is not part of the first screen: `make()` imports it and
 * returns the panel, which is then built. Until it is, its section is inert (its
 * form cannot work yet: its menus are the script's to fill) and calls to the panel
 * wait for it (`when`), or are dropped when nothing has asked for it: a panel
 * built later starts from the page's state as it is then.
 */
class LazyPanel {
  constructor(section, make) {
    this.section = $(section);
    this.make = make;
    this.panel = null;
    this.loading = null;
    this.section.inert = true;
    this.section.setAttribute('aria-busy', 'true');
  }

  /** The built panel, imported and built now if it is not yet (a promise). */
  load() {
    this.loading ??= this.make().then((panel) => {
      panel.build();
      this.panel = panel;
      this.section.inert = false;
      this.section.removeAttribute('aria-busy');
      return panel;
    });
    return this.loading;
  }

  /** Runs `call(panel)` now if the panel is built, once it is if it is on its way. */
  when(call) {
    if (this.panel) call(this.panel);
    else this.loading?.then(call, () => {}); // a failed import is reported where it was asked for
  }

  /** After the first screen: imports the script when the section comes near the
   *  viewport or the page is idle, whichever is first (a hidden section waits to
   *  be shown and scrolled to). */
  prefetch() {
    if (this.loading || this.watching) return;
    this.watching = new IntersectionObserver((entries) => {
      if (entries.some((e) => e.isIntersecting)) this.fetchNow();
    }, { rootMargin: NEAR });
    this.watching.observe(this.section);
    whenIdle(() => {
      if (!this.section.hidden) this.fetchNow();
    });
  }

  fetchNow() {
    this.watching.disconnect();
    this.load().catch((err) => fatal(`A part of the page (#${this.section.id}) failed to load: ${err.message ?? err}`));
  }
}

/** The compiled WebAssembly.Module at `url`. */
async function compile(url) {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url.pathname} answered ${response.status}`);
  try {
    return await WebAssembly.compileStreaming(response.clone());
  } catch {
    return WebAssembly.compile(await response.arrayBuffer()); // a host without the wasm MIME type
  }
}

/** The first screen's module. */
const loadModule = () => compile(new URL('../pkg/els_playground_bg.wasm', import.meta.url));

/** The explorer's module, compiled and instantiated on this thread (its panels'
 *  handles) on the first call; its workers instantiate the compiled module. */
let explorerLoading = null;
function explorer() {
  explorerLoading ??= (async () => {
    const [module, { default: init }] = await Promise.all([
      compile(new URL('../pkg/els_explorer_bg.wasm', import.meta.url)),
      import('../pkg/els_explorer.js'),
    ]);
    await init({ module_or_path: module });
    return module;
  })();
  return explorerLoading;
}

/** The n-link module (the n-link arm's simulation besides the explorer's code),
 *  compiled on the first call; only workers instantiate it. */
let nlinkLoading = null;
const nlinkModule = () => (nlinkLoading ??= compile(new URL('../pkg/els_nlink_bg.wasm', import.meta.url)));

/** Shows the page once its parts are built and the first run has started (or been
 *  refused), so that nothing moves as they arrive (style.css, `booting`). */
const reveal = () => document.body.classList.remove('booting');

/** Builds the page's parts on the compiled `module`, wires them and runs the scenario. */
async function start(module) {
  // The workers first: they compile their instances while the page is built.
  const first = new Runner(module, Math.min(navigator.hardwareConcurrency || 2, 5));
  const model = new ScenarioModel();
  // A plant the first screen's module does not simulate runs on the n-link module.
  const needsNlink = (scenario) => !model.simulates(scenario.plant.model);
  const runner = new RunnersByPlant(first, () => nlinkModule().then((m) => new Runner(m, first.size, undefined, { nlink: true })), needsNlink);
  // A link's ensemble and map run once the first runs are done.
  let linked = null;
  const session = new RunSession(model, runner, {
    inputs: (errors) => {
      toolbar.showInputs(errors);
      embed.reportInvalid(errors);
    },
    invalid: () => {
      rates.when((panel) => panel.cancel());
      reveal();
      pins.render();
    },
    scenario: (scenario) => {
      rates.when((panel) => panel.cancel());
      ensemble.when((panel) => panel.checkScenario(scenario));
    },
    charts: (fresh) => (fresh ? pins.showAll() : pins.relabel()),
    started: (schemes) => {
      reveal();
      embed.emit('run-started', { schemes });
      pins.render();
    },
    redraw: (firstShown) => view.draw(firstShown),
    stopDrawing: () => view.stop(),
    finished: async () => {
      const { metrics, statuses } = session.snapshot();
      embed.emit('run-finished', { metrics, statuses });
      lesson.runFinished();
      pins.render();
      await pins.simulate();
      pins.render();
      if (!session.done) return;
      for (const lazy of [rates, ensemble, map, claims]) lazy.prefetch();
      // The ensemble and the map a permalink defined run once.
      if (!linked) return;
      const { ensemble: runEnsemble, map: runMap } = linked;
      linked = null;
      // A panel may have refused its link's definition as it was built (a map over
      // a field the course page set): then it is not run.
      if (runEnsemble && model.state.ensemble) (await ensemble.load()).run();
      if (runMap && model.state.map) (await map.load()).run();
    },
  });
  const pins = new Pins(model, session, () => view.draw());
  const view = new RunView(model, session, pins, () => {
    rates.when((panel) => panel.showReport());
    map.when((panel) => panel.draw());
  }, (path, value) => toolbar.setField(path, value));
  const toolbar = new Toolbar(model, session, {
    plantShown: (plant) => view.player.showPlant(plant),
    plantChanged: () => map.when((panel) => panel.plantChanged()),
    view: () => view.draw(),
    restore: (value, by) => restore(value, by),
  });
  // The rate study, the ensemble, the map and the claims have a worker pool each
  // on the explorer's module, so that the main runs and their jobs never cancel
  // each other (a change of the page cancels the rate study).
  const rates = new LazyPanel('rate-section', async () => {
    const [explorerModule, { PanelPool }, { RateStudy }] = await Promise.all([explorer(), import('./explorer.js'), import('./rates.js')]);
    return new RateStudy(session, new PanelPool(explorerModule, runner.size, nlinkModule, needsNlink));
  });
  const ensemble = new LazyPanel('ens-section', async () => {
    const [explorerModule, { PanelPool }, { EnsemblePanel }] = await Promise.all([explorer(), import('./explorer.js'), import('./robustness.js')]);
    return new EnsemblePanel(model, session, new PanelPool(explorerModule, runner.size, nlinkModule, needsNlink), () => view.draw());
  });
  const map = new LazyPanel('map-section', async () => {
    const [explorerModule, { PanelPool }, { MapPanel }] = await Promise.all([explorer(), import('./explorer.js'), import('./maps.js')]);
    return new MapPanel(model, session, new PanelPool(explorerModule, runner.size, nlinkModule, needsNlink));
  });
  const claims = new LazyPanel('claims-section', async () => {
    const [explorerModule, { PanelPool }, { ClaimsPanel }] = await Promise.all([explorer(), import('./explorer.js'), import('./claims.js')]);
    return new ClaimsPanel(model, new PanelPool(explorerModule, runner.size, nlinkModule, needsNlink));
  });
  const embed = new EmbedApi(model, session, toolbar, (value, by) => restore(value, by));

  /** Makes the saved state `value` the page's, as a change `by` the student (a
   *  file) or the course page (set-state), the way Back and Forward take a URL's,
   *  with the state's pins, ensemble and map, which run again once the next runs
   *  are done, and with its lesson progress; the caller runs it. The model's
   *  answer: { errors } when it refused the state (nothing changed), else
   *  { plantChanged, kept, lesson }. */
  function restore(value, by) {
    const before = pins.all();
    const result = model.restore(value, by);
    if (result.errors) return result;
    pins.replace(before, by);
    toolbar.showState(result.plantChanged);
    ensemble.when((panel) => panel.restore());
    map.when((panel) => panel.fillChoices());
    lesson.resume(result.lesson);
    linked = { ensemble: Boolean(model.state.ensemble), map: Boolean(model.state.map) };
    return result;
  }
  const lesson = new LessonPanel(model, session, toolbar, embed, async () => {
    await explorer();
    return (await import('../pkg/els_explorer.js')).LessonPlan;
  });

  // The page is built in a few tasks, so that no one of them holds the main thread
  // long (the page is hidden until the first run starts: `reveal`).
  await nextTask();
  toolbar.build();
  toolbar.buildSchemeToggles();
  toolbar.buildFieldControls();
  toolbar.applyEmbed();
  view.player.build();
  pins.build();
  await nextTask();
  // A link's ensemble or map: its panel is part of this first screen.
  linked = { ensemble: Boolean(model.state.ensemble), map: Boolean(model.state.map) };
  await Promise.all([linked.ensemble && ensemble.load(), linked.map && map.load()]);
  // A lesson's first step sets the page up before the first run.
  await lesson.open();
  embed.build();
  lesson.begin();
  session.refresh();
  new ResizeObserver((entries) => view.onResize(entries.at(-1).target.clientWidth)).observe($('plots'));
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
    await start(module);
  } catch (err) {
    fatal(`The playground failed to start: ${err.message ?? err}`);
  }
}

window.addEventListener('error', (e) => fatal(`Unexpected error: ${e.message}`));
window.addEventListener('unhandledrejection', (e) => fatal(`Unexpected error: ${e.reason?.message ?? e.reason}`));
boot();
