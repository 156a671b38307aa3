// The surface vessel seen from above at the cursor time: the figure of eight it
// follows, one hull per scheme in its colour (faded and crossed out once its run
// has stopped, as the arm view marks it), the desired pose dashed. North (x) is
// up and east (y) to the right, so a heading ψ points sin ψ to the right and cos ψ up.
import { clearFrame, crossOut, inkOf, resized, sampleAt, stoppedAt } from './arm.js';

export class VesselView {
  constructor(canvas) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
  }

  /**
   * Draws the poses at `t`. `runs` is a list of { color, columns } with
   * trace columns t, q1 (x), q2 (y), q3 (ψ) and qd1-qd3; `view` is the module's
   * plant view ({ north, east }: how far the path reaches from its centre). North
   * and east take one scale, so the path keeps its shape, and the canvas takes the
   * path's aspect; the hull is drawn at a tenth of the path's longer span, whatever
   * the ship's length (the legend says it is not to scale).
   */
  draw(t, runs, view) {
    const { ctx, canvas } = this;
    const withData = runs.filter((r) => r.columns.t.length > 0);
    // The path's reach from its centre, north (x) and east (y), in m, the module's,
    // with a margin on every side.
    const margin = 0.3 * Math.max(view.north, view.east);
    const [east, north] = [2 * (view.east + margin), 2 * (view.north + margin)];
    // The canvas takes the path's aspect: its height follows its width.
    const aspect = `${east.toFixed(3)} / ${north.toFixed(3)}`;
    if (canvas.style.aspectRatio !== aspect) {
      canvas.style.aspectRatio = aspect;
      resized(canvas);
    }
    const [width, height] = clearFrame(canvas, ctx);
    const scale = Math.min(width / east, height / north);
    const toPx = (x, y) => [width / 2 + y * scale, height / 2 - x * scale];
    const stroke = inkOf(canvas);
    if (withData.length === 0) return;
    // The path, from the reference columns of the longest run.
    const c = withData.reduce((a, b) => (b.columns.t.length > a.columns.t.length ? b : a)).columns;
    ctx.strokeStyle = stroke;
    ctx.globalAlpha = 0.3;
    ctx.lineWidth = 1;
    ctx.setLineDash([]);
    ctx.beginPath();
    const step = Math.max(1, Math.floor(c.t.length / 600));
    for (let k = 0; k < c.t.length; k += step) {
      const [px, py] = toPx(c.qd1[k], c.qd2[k]);
      if (k === 0) ctx.moveTo(px, py);
      else ctx.lineTo(px, py);
    }
    ctx.stroke();
    ctx.globalAlpha = 1;
    const length = 0.2 * Math.max(view.north, view.east);
    const hull = (x, y, psi, color, dashed) => {
      // Bow at +length/2 along the heading, a pointed hull in body coordinates.
      const body = [[0.5, 0], [0.2, 0.18], [-0.5, 0.18], [-0.5, -0.18], [0.2, -0.18]];
      const [s, co] = [Math.sin(psi), Math.cos(psi)];
      ctx.beginPath();
      body.forEach(([bx, by], k) => {
        const [px, py] = toPx(x + length * (co * bx - s * by), y + length * (s * bx + co * by));
        if (k === 0) ctx.moveTo(px, py);
        else ctx.lineTo(px, py);
      });
      ctx.closePath();
      ctx.strokeStyle = color;
      ctx.lineWidth = dashed ? 1.5 : 2.5;
      ctx.setLineDash(dashed ? [5, 4] : []);
      ctx.stroke();
      ctx.setLineDash([]);
    };
    const k0 = sampleAt(c.t, t);
    if (k0 >= 0) hull(c.qd1[k0], c.qd2[k0], c.qd3[k0], stroke, true);
    for (const run of withData) {
      const r = run.columns;
      const k = sampleAt(r.t, t);
      if (k < 0) continue;
      // A run that stopped before `t` is drawn faded where it stopped, with a cross.
      const stopped = stoppedAt(r.t, k, t);
      ctx.globalAlpha = stopped ? 0.4 : 1;
      hull(r.q1[k], r.q2[k], r.q3[k], run.color, false);
      if (stopped) crossOut(ctx, toPx(r.q1[k], r.q2[k]), run.color);
      ctx.globalAlpha = 1;
    }
  }
}
