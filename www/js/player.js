// The animation player: the plant's view, the time slider, play and pause, and the
// cursor that moves over every chart and the plant's view.
import { $ } from './dom.js';
import { Arm, resized } from './arm.js';
import { VesselView } from './vessel.js';

export class Player {
  /** Shows the runs of `session` on `plots` (a Plots) and the plant's view. */
  constructor(session, plots) {
    this.session = session;
    this.plots = plots;
    // One drawing per kind of plant view the module names (a plant's `view.kind`).
    this.views = { arm: new Arm($('arm-canvas')), vessel: new VesselView($('arm-canvas')) };
    this.cursor = 0;
    this.playing = false;
  }

  build() {
    const scrub = $('scrubber');
    scrub.addEventListener('input', () => {
      this.playing = false;
      $('play').textContent = 'Play';
      this.moveCursor((Number(scrub.value) / 1000) * (this.tEnd || 0));
    });
    $('play').addEventListener('click', () => {
      this.playing = !this.playing;
      $('play').textContent = this.playing ? 'Pause' : 'Play';
      if (this.playing) {
        if (this.cursor >= this.tEnd) this.cursor = 0;
        let last = performance.now();
        const tick = (now) => {
          if (!this.playing) return;
          const speed = Number($('speed').value);
          this.moveCursor(Math.min(this.tEnd, this.cursor + ((now - last) / 1000) * speed));
          last = now;
          if (this.cursor >= this.tEnd) {
            this.playing = false;
            $('play').textContent = 'Play';
            return;
          }
          requestAnimationFrame(tick);
        };
        requestAnimationFrame(tick);
      }
    });
  }

  /** Names the view after `plant`; a plant without a view of its own hides it. */
  showPlant(plant) {
    $('arm-canvas').setAttribute('aria-label', `${plant.label} at the cursor time`);
    // The arm's view is square; another view takes the aspect it draws (style.css).
    $('arm-canvas').dataset.view = plant.view.kind;
    resized($('arm-canvas'));
    $('arm-section').classList.toggle('no-view', !this.views[plant.view.kind]);
  }

  /** Follows the hovered time `t` on a chart, unless the animation plays. */
  hover(t) {
    if (!this.playing) this.moveCursor(Math.min(t, this.tEnd));
  }

  /** Takes the runs' end `tEnd`, the cursor kept within it. */
  setEnd(tEnd) {
    this.tEnd = tEnd;
    this.cursor = Math.min(this.cursor, this.tEnd);
    this.moveCursor(this.cursor);
  }

  moveCursor(t) {
    const { session } = this;
    this.cursor = t;
    $('cursor-time').textContent = `t = ${t.toFixed(2)} s`;
    if (this.tEnd > 0) $('scrubber').value = String(Math.round((t / this.tEnd) * 1000));
    this.plots.setCursor(t);
    const runs = session.enabledWithResults().map((s) => ({ color: s.color, columns: session.results.get(s.name).columns }));
    // A plant without a view of its own has no animation (the section is hidden).
    const view = session.charts?.plantView();
    if (view) this.views[view.kind]?.draw(t, runs, view);
  }
}
