// The arm drawn as the chain of its links (the module's lengths) at the cursor time,
// one pose per scheme in its colour (faded and crossed out once its run has
// stopped), the desired pose dashed.
/** Index of the last sample at or before `t` in the sorted times `ts`. */
export function sampleAt(ts, t) {
  let lo = 0;
  let hi = ts.length - 1;
  if (hi < 0) return -1;
  if (t >= ts[hi]) return hi;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (ts[mid] <= t) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

/** The displayed size of each canvas drawn on, [width, height] in CSS pixels, kept
 *  by a ResizeObserver (read when the page is laid out already), so that drawing a
 *  frame never has the page laid out again to measure its canvas. */
const sizes = new WeakMap();
const sizeWatch = new ResizeObserver((entries) => {
  for (const { target } of entries) sizes.set(target, [target.clientWidth, target.clientHeight]);
});

/** Forgets the size kept for `canvas`, which the caller has just restyled: the next
 *  frame measures it. */
export function resized(canvas) {
  sizes.delete(canvas);
}

/** The colour of each canvas's text (its lines are drawn in it), read once per
 *  colour scheme rather than with a style recalculation per frame. */
let inks = new WeakMap();
window.matchMedia('(prefers-color-scheme: dark)').addEventListener('change', () => { inks = new WeakMap(); });
export function inkOf(canvas) {
  if (!inks.has(canvas)) inks.set(canvas, getComputedStyle(canvas).color);
  return inks.get(canvas);
}

/** Sizes `canvas` to its displayed size at the screen's pixel ratio, clears it and
 *  returns [width, height] in CSS pixels. */
export function clearFrame(canvas, ctx) {
  if (!sizes.has(canvas)) {
    sizes.set(canvas, [canvas.clientWidth, canvas.clientHeight]);
    sizeWatch.observe(canvas);
  }
  const dpr = window.devicePixelRatio || 1;
  const [shownWidth, shownHeight] = sizes.get(canvas);
  const width = shownWidth || 320;
  const height = shownHeight || width;
  if (canvas.width !== Math.round(width * dpr) || canvas.height !== Math.round(height * dpr)) {
    canvas.width = Math.round(width * dpr);
    canvas.height = Math.round(height * dpr);
  }
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.clearRect(0, 0, width, height);
  return [width, height];
}

/** Crosses out the point [x, y] in `color`: the mark of a run that has stopped. */
export function crossOut(ctx, [x, y], color) {
  ctx.strokeStyle = color;
  ctx.lineWidth = 2.5;
  ctx.setLineDash([]);
  ctx.beginPath();
  ctx.moveTo(x - 7, y - 7);
  ctx.lineTo(x + 7, y + 7);
  ctx.moveTo(x + 7, y - 7);
  ctx.lineTo(x - 7, y + 7);
  ctx.stroke();
}

/** Whether a run whose samples are at the times `ts`, shown at its sample `k` for
 *  the time `t`, has stopped before `t`: it is then drawn faded and crossed out. */
export function stoppedAt(ts, k, t) {
  return k === ts.length - 1 && t > ts[k];
}

export class Arm {
  constructor(canvas) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
  }

  /**
   * Draws the poses at time `t`. `runs` is a list of { color, columns } with trace
   * columns t, q1…qn and qd1…qdn; `view` is the module's plant view ({ links: lengths }).
   */
  draw(t, runs, view) {
    const { ctx, canvas } = this;
    const [size] = clearFrame(canvas, ctx);
    const { links } = view;
    const reach = links.reduce((a, b) => a + b, 0);
    const scale = (size * 0.45) / reach;
    const cx = size / 2;
    const cy = size / 2;
    const toPx = ([x, y]) => [cx + x * scale, cy - y * scale];
    // The chain from the base: each joint's angle is relative to the link before.
    const pose = (angles) => {
      const points = [[0, 0]];
      let [x, y, phi] = [0, 0, 0];
      links.forEach((length, i) => {
        phi += angles[i];
        x += length * Math.cos(phi);
        y += length * Math.sin(phi);
        points.push([x, y]);
      });
      return points.map(toPx);
    };
    const at = (c, stem, k) => links.map((_, i) => c[`${stem}${i + 1}`][k]);
    const stroke = inkOf(canvas);
    ctx.strokeStyle = stroke;
    ctx.globalAlpha = 0.25;
    ctx.beginPath();
    ctx.arc(cx, cy, reach * scale, 0, 2 * Math.PI);
    ctx.stroke();
    ctx.globalAlpha = 1;
    const line = (points, color, width, dash) => {
      ctx.strokeStyle = color;
      ctx.lineWidth = width;
      ctx.setLineDash(dash);
      ctx.beginPath();
      ctx.moveTo(...points[0]);
      for (const p of points.slice(1)) ctx.lineTo(...p);
      ctx.stroke();
      ctx.setLineDash([]);
      for (const p of points.slice(1)) {
        ctx.fillStyle = color;
        ctx.beginPath();
        ctx.arc(p[0], p[1], width + 1, 0, 2 * Math.PI);
        ctx.fill();
      }
    };
    // The desired pose from the run that lasted longest, so that it keeps moving
    // after a scheme stops early.
    const longest = runs.reduce((a, b) => (!a || b.columns.t.length > a.columns.t.length ? b : a), null);
    for (const run of runs) {
      const c = run.columns;
      const k = sampleAt(c.t, t);
      if (k < 0) continue;
      const points = pose(at(c, 'q', k));
      // A run that stopped before `t` is drawn faded where it stopped, with a cross.
      const stopped = stoppedAt(c.t, k, t);
      ctx.globalAlpha = stopped ? 0.4 : 1;
      line(points, run.color, 3, []);
      if (stopped) crossOut(ctx, points[points.length - 1], run.color);
      ctx.globalAlpha = 1;
    }
    if (longest) {
      const c = longest.columns;
      const k = sampleAt(c.t, t);
      if (k >= 0) line(pose(at(c, 'qd', k)), stroke, 1.5, [5, 4]);
    }
    ctx.fillStyle = stroke;
    ctx.fillRect(cx - 6, cy - 3, 12, 6);
  }
}
