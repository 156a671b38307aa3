// The charts: SVG drawn by the WASM module's plotters code, shown as images (inert:
// an image never runs script), with a time cursor laid over each plotting area.
// Hovering or touching a chart reads every curve's value at that time off the
// module; a drag selects a time window, a double click returns to the whole run;
// each chart with bounds can fit its curves or show the bounds. Titles come with
// the chart from the module, the same text the SVG shows; so does the line under
// each chart saying what to look for, and what each legend entry means.

import { nextTask } from './dom.js';

const HEIGHT = 270;
const DARK = window.matchMedia('(prefers-color-scheme: dark)');
/** Rows of a chart's data table. */
const TABLE_ROWS = 21;
/** A drag shorter than this (in CSS pixels) is a tap or a click, not a window. */
const DRAG = 6;
/** Least height and width of a legend entry's hotspot, in chart pixels: a finger's
 *  target (WCAG 2.5.8), and no more than the legend's rows are apart, so that the
 *  hotspots of two rows never overlap. */
const SPOT_HEIGHT = 24;
/** The main thread's time a draw takes before it lets the page handle input and
 *  paint (a task under the 50 ms that makes input feel late, with room for the
 *  frame that follows). */
const SLICE_MS = 16;

function download(blob, name) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 10_000);
}

/** Rasterises an SVG blob at twice its size and downloads it as PNG. */
async function downloadPng(svgBlob, width, height, name) {
  const url = URL.createObjectURL(svgBlob);
  try {
    const img = new Image();
    img.src = url;
    await img.decode();
    const canvas = document.createElement('canvas');
    canvas.width = width * 2;
    canvas.height = height * 2;
    const ctx = canvas.getContext('2d');
    ctx.scale(2, 2);
    ctx.drawImage(img, 0, 0, width, height);
    const png = await new Promise((ok) => canvas.toBlob(ok, 'image/png'));
    download(png, name);
  } finally {
    URL.revokeObjectURL(url);
  }
}

function button(text, label, onClick) {
  const b = document.createElement('button');
  b.type = 'button';
  b.textContent = text;
  if (label) b.setAttribute('aria-label', label);
  b.addEventListener('click', onClick);
  return b;
}

export class Plots {
  /**
   * `on` holds the page's handlers: error(message), hover(t) while a chart is
   * hovered or touched, window(from, to) after a drag, reset() on a double click,
   * scale(signal, scale) when a chart's scale button is pressed, theme() when
   * the colour scheme changes, mayOffer(path) whether the reader may change the
   * field at `path`, and edit(path, value) when an offered change is taken.
   */
  constructor(container, on) {
    this.container = container;
    this.on = on;
    DARK.addEventListener('change', () => this.on.theme());
    this.items = [];
    // Renders so far; the latest's promise, settled once its charts are all drawn.
    this.generation = 0;
    this.settled = Promise.resolve(true);
    // Ids of the legend explanations, unique on the page.
    this.tips = 0;
  }

  clear() {
    this.cancel();
    this.items = [];
    this.container.replaceChildren();
  }

  /**
   * Draws every signal in `signals` for `schemes`: overlaid, or one column per
   * scheme. `scales` maps a signal's name to "fit" or "bounds" where the reader
   * chose one; `bounded` holds the signals that have bounds to show; `available`
   * is the width of the charts' area; `shown()`, if given, is called once the first
   * charts are in place. Resolves once every chart is drawn, the charts' area
   * `aria-busy` until then.
   */
  render(charts, { signals, schemes, view, window, scales, bounded, available, shown }) {
    this.generation += 1;
    this.settled = this.paint(this.generation, charts, { signals, schemes, view, window, scales, bounded, available, shown });
    return this.settled;
  }

  /** Stops the render in progress, if any, between two of its tasks: the charts
   *  stay as far as they were drawn. */
  cancel() {
    this.generation += 1;
    this.settled = Promise.resolve(true);
    this.container.removeAttribute('aria-busy');
  }

  /** The work of `render`, in tasks of about SLICE_MS: each new chart takes the
   *  place of the one it replaces, so that nothing moves, and the page answers input
   *  between two tasks. A newer render (or a clear) takes over between two tasks;
   *  the promise then settles with the newer one. */
  async paint(generation, charts, { signals, schemes, view, window, scales, bounded, available, shown }) {
    // An offered change keeps the keyboard focus across the redraws its runs bring.
    this.refocus ||= Boolean(document.activeElement?.classList.contains('offer'));
    // Charts take the page's colour scheme.
    const theme = DARK.matches ? 'dark' : 'light';
    this.charts = charts;
    this.container.classList.toggle('side', view === 'side');
    const columns = view === 'side' ? schemes : [null];
    // Overlaid charts pair up (joint 1 | joint 2) on a wide screen.
    const perRow = view === 'side' ? Math.max(1, columns.length) : available >= 1000 && signals.length > 1 ? 2 : 1;
    this.container.style.setProperty('--columns', String(perRow));
    const gap = 12;
    const width = Math.max(240, Math.min(1400, Math.floor((available - gap * (perRow - 1)) / perRow) - 2));
    this.container.setAttribute('aria-busy', 'true');
    // The change the module offers beside a chart (the sampled view of SMC's
    // torque), under the first chart that has one only.
    let offered = false;
    let placed = 0;
    let sliceStart = performance.now();
    for (const signal of signals) {
      const scale = scales[signal];
      const yRange = view === 'side' && !window ? charts.yRange(signal, schemes, scale) : undefined;
      for (const scheme of columns) {
        if (performance.now() - sliceStart > SLICE_MS) {
          if (shown) shown();
          shown = null;
          await nextTask();
          if (generation !== this.generation) return this.settled;
          sliceStart = performance.now();
        }
        const only = scheme ? [scheme] : schemes;
        let chart;
        try {
          chart = charts.svg(signal, width, HEIGHT, only, window ?? undefined, yRange, scale, theme);
        } catch (err) {
          this.on.error(`drawing ${signal}: ${err.message}`);
          continue;
        }
        const alt = charts.describe(signal, only, window ?? undefined);
        const look = charts.lookFor(signal, only, window ?? undefined);
        const offer = offered ? undefined : charts.sampledView(signal, only);
        const usable = offer && this.on.mayOffer(offer.path) ? offer : undefined;
        offered ||= Boolean(usable);
        this.place(placed, { signal, scheme, only, window, chart, width, alt, look, offer: usable, bounded: bounded.has(signal) });
        placed += 1;
        chart.free();
      }
    }
    if (shown) shown();
    while (this.container.children.length > placed) this.container.lastElementChild.remove();
    this.items.length = placed;
    this.container.removeAttribute('aria-busy');
    return true;
  }

  /** Puts the chart of `drawn` (what `render` computed for it) at position `index`,
   *  in place of the one there. */
  place(index, drawn) {
    const { figure, item } = this.figure(drawn);
    const old = this.container.children[index];
    if (old) old.replaceWith(figure);
    else this.container.append(figure);
    this.items[index] = item;
  }

  /** The figure of one chart, with its item (what the cursor and the readout need). */
  figure({ signal, scheme, only, window, chart, width, alt, look, offer, bounded }) {
    // A data: URL, not a blob: one: making a Blob and its URL costs the main thread
    // a round trip to the browser per chart, each time the charts are drawn.
    const { svg } = chart;
    const blob = () => new Blob([svg], { type: 'image/svg+xml' });
    const figure = document.createElement('figure');
    figure.className = 'plot';
    figure.dataset.signal = signal;
    figure.dataset.scale = chart.scale;
    if (scheme) figure.dataset.scheme = scheme;
    figure.dataset.window = `${chart.t0},${chart.t1}`;
    figure.dataset.legend = chart.legend.join(',');
    figure.dataset.area = [chart.left, chart.top, chart.right, chart.bottom].join(',');
    const frame = document.createElement('div');
    frame.className = 'frame';
    const img = document.createElement('img');
    // The text alternative says what the curves do, from the run's own numbers.
    img.alt = alt;
    const name = chart.title + (scheme ? ` (${scheme})` : '');
    img.width = width;
    img.height = HEIGHT;
    img.decoding = 'async';
    img.draggable = false;
    img.src = `data:image/svg+xml;charset=utf-8,${encodeURIComponent(svg)}`;
    img.addEventListener('load', () => { figure.dataset.ready = '1'; }, { once: true });
    const cursor = document.createElement('div');
    cursor.className = 'cursor';
    cursor.setAttribute('aria-hidden', 'true');
    const selection = document.createElement('div');
    selection.className = 'selection';
    selection.hidden = true;
    const readout = document.createElement('div');
    readout.className = 'readout';
    readout.hidden = true;
    frame.append(img, cursor, selection, readout, ...this.legendSpots(chart, width));
    const caption = document.createElement('figcaption');
    caption.append(this.dataTable(signal, only, window, name));
    if (bounded) {
      const showing = chart.scale === 'bounds';
      const toggle = button('Show bounds', null, () => this.on.scale(signal, showing ? 'fit' : 'bounds'));
      toggle.className = 'scale';
      toggle.setAttribute('aria-pressed', String(showing));
      toggle.title = showing ? 'The axis includes the bounds; press to fit the curves' : 'The axis fits the curves; press to include the bounds';
      caption.append(toggle);
    }
    const file = `${signal}${scheme ? '-' + scheme : ''}`;
    caption.append(
      button('SVG', `SVG: download ${name} as SVG`, () => download(blob(), `${file}.svg`)),
      button('PNG', `PNG: download ${name} as PNG`, () => downloadPng(blob(), width, HEIGHT, `${file}.png`).catch((e) => this.on.error(`PNG export: ${e.message}`))),
    );
    // What to look for, in words from the run's own numbers (over the time window).
    const hint = document.createElement('p');
    hint.className = 'look';
    const lead = document.createElement('strong');
    lead.textContent = 'What to look for: ';
    hint.append(lead, look);
    hint.hidden = !look;
    if (offer) hint.append(' ', this.offerButton(offer));
    figure.append(frame, hint, caption);
    const area = { left: chart.left, right: chart.right, top: chart.top, bottom: chart.bottom, t0: chart.t0, t1: chart.t1 };
    const item = { signal, only, img, cursor, selection, readout, area, width };
    this.listen(frame, item);
    return { figure, item };
  }

  /** The button of a change the module offers beside a chart (`offer`: its words,
   *  what it does, the field's path and value). The charts are drawn again once
   *  the change runs, so the button that takes its place keeps the keyboard focus. */
  offerButton(offer) {
    const b = button(offer.label, null, () => {
      this.refocus = true;
      this.on.edit(offer.path, offer.value);
    });
    b.className = 'offer';
    b.title = offer.about;
    b.dataset.path = offer.path;
    b.dataset.value = String(offer.value);
    // The reader moved on if the focus is elsewhere than on the page or the button
    // this one replaces.
    const focus = document.activeElement;
    const elsewhere = focus && focus !== document.body && !focus.classList.contains('offer');
    if (this.refocus && elsewhere) this.refocus = false;
    if (this.refocus) {
      // After this draw has placed the button (a microtask: a hidden page runs no
      // animation frames).
      queueMicrotask(() => {
        if (b.isConnected) {
          b.focus({ preventScroll: true });
          this.refocus = false;
        }
      });
    }
    return b;
  }

  /** Focusable hotspots over the legend entries drawn in the SVG: each names its
   *  entry and explains it (a scheme's law, the reference, a pin, bounds off the
   *  axis) on hover, keyboard focus and tap, as the scheme toggles do. Placed in
   *  percent of the chart, so they stay on their entries when the image scales. */
  legendSpots(chart, width) {
    const out = [];
    for (const entry of chart.entries) {
      const id = `legend-tip-${++this.tips}`;
      const spot = document.createElement('button');
      spot.type = 'button';
      spot.className = 'legend-spot';
      const middle = (entry.top + entry.bottom) / 2;
      const height = Math.max(SPOT_HEIGHT, entry.bottom - entry.top);
      // In percent of the chart, and never less than SPOT_HEIGHT CSS pixels each
      // way, centred on the entry's row.
      const h = `max(${SPOT_HEIGHT}px, ${(height / HEIGHT) * 100}%)`;
      Object.assign(spot.style, {
        left: `${(entry.left / width) * 100}%`,
        width: `max(${SPOT_HEIGHT}px, ${((entry.right - entry.left) / width) * 100}%)`,
        top: `calc(${(middle / HEIGHT) * 100}% - ${h} / 2)`,
        height: h,
      });
      const name = document.createElement('span');
      name.className = 'sr-only';
      name.textContent = entry.label;
      spot.append(name);
      spot.dataset.label = entry.label;
      spot.setAttribute('aria-describedby', id);
      const tip = document.createElement('span');
      tip.className = 'legend-tip';
      tip.id = id;
      tip.setAttribute('role', 'tooltip');
      const title = document.createElement('strong');
      title.textContent = `${entry.label}: `;
      tip.append(title, entry.about);
      // Below the entry, kept inside the chart on the right.
      tip.style.left = `min(${(entry.left / width) * 100}%, calc(100% - var(--tip-width) - 4px))`;
      tip.style.top = `${((middle + height / 2) / HEIGHT) * 100}%`;
      // A tap (or a click) opens and closes it; Escape or leaving closes it.
      spot.addEventListener('click', () => spot.classList.toggle('open'));
      spot.addEventListener('blur', () => spot.classList.remove('open'));
      spot.addEventListener('keydown', (e) => { if (e.key === 'Escape') spot.classList.remove('open'); });
      // Not a reading of the curves, the start of a drag across the chart, nor a
      // double click's reset.
      for (const type of ['pointerdown', 'pointermove', 'dblclick']) spot.addEventListener(type, (e) => e.stopPropagation());
      out.push(spot, tip);
    }
    return out;
  }

  /** A "Data" toggle that shows the chart's curves as a table of TABLE_ROWS rows
   *  (each curve's sample nearest the row's time), built when first opened. */
  dataTable(signal, only, window, name) {
    const details = document.createElement('details');
    details.className = 'data';
    const summary = document.createElement('summary');
    summary.textContent = 'Data';
    summary.setAttribute('aria-label', `Data of ${name} as a table`);
    details.append(summary);
    details.addEventListener('toggle', () => {
      if (!details.open || details.querySelector('table')) return;
      let data;
      try {
        data = this.charts.table(signal, only, window ?? undefined, TABLE_ROWS);
      } catch (err) {
        this.on.error(`table of ${signal}: ${err.message}`);
        return;
      }
      const table = document.createElement('table');
      const caption = document.createElement('caption');
      caption.textContent = `${name}: every curve at ${TABLE_ROWS} times (the full traces: the CSV buttons at the top)`;
      const head = document.createElement('tr');
      for (const c of data.columns) {
        const th = document.createElement('th');
        th.scope = 'col';
        th.textContent = c;
        head.append(th);
      }
      const body = document.createElement('tbody');
      data.rows.forEach((row, i) => {
        const tr = document.createElement('tr');
        row.forEach((v, k) => {
          const cell = document.createElement(k === 0 ? 'th' : 'td');
          if (k === 0) cell.scope = 'row';
          cell.textContent = data.texts[i][k];
          cell.dataset.value = v === null ? '' : String(v);
          tr.append(cell);
        });
        body.append(tr);
      });
      const thead = document.createElement('thead');
      thead.append(head);
      table.append(caption, thead, body);
      const wrap = document.createElement('div');
      wrap.className = 'data-wrap';
      wrap.append(table);
      details.append(wrap);
    });
    return details;
  }

  /** The time under the pointer of `event` on `item`'s chart, clamped to its window. */
  timeAt(item, event) {
    const { img, area, width } = item;
    const box = img.getBoundingClientRect();
    const x = ((event.clientX - box.left) * width) / (box.width || width);
    const f = Math.min(1, Math.max(0, (x - area.left) / (area.right - area.left || 1)));
    return area.t0 + f * (area.t1 - area.t0);
  }

  listen(frame, item) {
    let drag = null;
    frame.addEventListener('pointerdown', (e) => {
      if (e.button !== 0) return;
      drag = { x: e.clientX, t: this.timeAt(item, e) };
      frame.setPointerCapture(e.pointerId);
      this.hover(item, e);
    });
    frame.addEventListener('pointermove', (e) => {
      this.hover(item, e);
      if (drag) this.showSelection(item, drag, e);
    });
    const end = (e, apply) => {
      if (!drag) return;
      const from = drag;
      drag = null;
      item.selection.hidden = true;
      if (apply && Math.abs(e.clientX - from.x) >= DRAG) {
        const t = this.timeAt(item, e);
        this.on.window(Math.min(from.t, t), Math.max(from.t, t));
      }
    };
    frame.addEventListener('pointerup', (e) => end(e, true));
    frame.addEventListener('pointercancel', (e) => end(e, false));
    frame.addEventListener('pointerleave', (e) => {
      if (!drag && e.pointerType === 'mouse') item.readout.hidden = true;
    });
    frame.addEventListener('dblclick', () => this.on.reset());
  }

  showSelection(item, drag, e) {
    const box = item.img.getBoundingClientRect();
    const a = Math.min(drag.x, e.clientX) - box.left;
    const b = Math.max(drag.x, e.clientX) - box.left;
    const scale = (box.height || HEIGHT) / HEIGHT;
    Object.assign(item.selection.style, {
      left: `${a}px`, width: `${b - a}px`, top: `${item.area.top * scale}px`, height: `${(item.area.bottom - item.area.top) * scale}px`,
    });
    item.selection.hidden = Math.abs(e.clientX - drag.x) < DRAG;
  }

  /** Shows the values of every curve of `item`'s chart at the pointer's time, and
   *  moves every chart's cursor there. */
  hover(item, e) {
    const t = this.timeAt(item, e);
    let readout;
    try {
      readout = this.charts.readout(item.signal, t, item.only);
    } catch {
      return; // the charts were replaced while the pointer moved
    }
    const box = item.readout;
    const head = document.createElement('div');
    head.className = 'readout-time';
    head.textContent = readout.time;
    box.replaceChildren(head);
    box.dataset.t = String(t);
    for (const r of readout.readings) {
      const row = document.createElement('div');
      row.className = r.dashed ? 'reading pinned' : 'reading';
      row.style.setProperty('--scheme', r.color);
      row.dataset.label = r.label;
      row.dataset.value = r.value === null ? '' : String(r.value);
      row.textContent = r.text;
      box.append(row);
    }
    box.hidden = false;
    // Keep the box clear of the pointer: left of it on the right half.
    const frameBox = item.img.getBoundingClientRect();
    const x = e.clientX - frameBox.left;
    box.style.left = x > frameBox.width / 2 ? '' : `${x + 14}px`;
    box.style.right = x > frameBox.width / 2 ? `${frameBox.width - x + 14}px` : '';
    this.on.hover(t);
  }

  /** Moves the time cursor of every chart to `t`: in percent of the chart, so that
   *  moving it never has the page laid out again to measure the chart. */
  setCursor(t) {
    for (const { cursor, area, width } of this.items) {
      const f = Math.min(1, Math.max(0, (t - area.t0) / (area.t1 - area.t0 || 1)));
      cursor.style.left = `${((area.left + f * (area.right - area.left)) / width) * 100}%`;
      cursor.style.top = `${(area.top / HEIGHT) * 100}%`;
      cursor.style.height = `${((area.bottom - area.top) / HEIGHT) * 100}%`;
    }
  }
}

export { DARK, download };
