// The animation player: the time slider, play and pause, and the cursor that moves
// over every chart and the plant's view.
import { $ } from './dom.js';

/** Methods of the page's App. */
export const player = {
  buildArmControls() {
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
  },

  moveCursor(t) {
    this.cursor = t;
    $('cursor-time').textContent = `t = ${t.toFixed(2)} s`;
    if (this.tEnd > 0) $('scrubber').value = String(Math.round((t / this.tEnd) * 1000));
    this.plots.setCursor(t);
    const runs = this.enabledWithResults().map((s) => ({ color: s.color, columns: this.results.get(s.name).columns }));
    // A plant without a view of its own has no animation (the section is hidden).
    this.views[this.plant.name]?.draw(t, runs, this.scenarioUsed.plant);
  }
};
