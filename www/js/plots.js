// The charts: SVG drawn by the WASM module's plotters code, shown as images (inert:
// an image never runs script), with a time cursor laid over each plotting area.
// Titles come with the chart from the module, the same text the SVG shows.

const HEIGHT = 250;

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

export class Plots {
  constructor(container, onError) {
    this.container = container;
    this.onError = onError;
    this.items = [];
    this.urls = [];
  }

  clear() {
    for (const u of this.urls) URL.revokeObjectURL(u);
    this.urls = [];
    this.items = [];
    this.container.replaceChildren();
  }

  /** Draws every signal in `signals` for `schemes`: overlaid, or one column per scheme. */
  render(charts, { signals, schemes, view, window }) {
    this.clear();
    this.container.classList.toggle('side', view === 'side');
    const columns = view === 'side' ? schemes : [null];
    const available = this.container.clientWidth || 800;
    // Overlaid charts pair up (joint 1 | joint 2) on a wide screen.
    const perRow = view === 'side' ? Math.max(1, columns.length) : available >= 1000 && signals.length > 1 ? 2 : 1;
    this.container.style.setProperty('--columns', String(perRow));
    const gap = 12;
    const width = Math.max(240, Math.min(1400, Math.floor((available - gap * (perRow - 1)) / perRow)));
    for (const signal of signals) {
      const yRange = view === 'side' && !window ? charts.yRange(signal, schemes) : undefined;
      for (const scheme of columns) {
        const only = scheme ? [scheme] : schemes;
        let chart;
        try {
          chart = charts.svg(signal, width, HEIGHT, only, window ?? undefined, yRange);
        } catch (err) {
          this.onError(`drawing ${signal}: ${err.message}`);
          continue;
        }
        this.add(signal, scheme, chart, width);
        chart.free();
      }
    }
  }

  add(signal, scheme, chart, width) {
    const blob = new Blob([chart.svg], { type: 'image/svg+xml' });
    const url = URL.createObjectURL(blob);
    this.urls.push(url);
    const figure = document.createElement('figure');
    figure.className = 'plot';
    figure.dataset.signal = signal;
    if (scheme) figure.dataset.scheme = scheme;
    figure.dataset.window = `${chart.t0},${chart.t1}`;
    const frame = document.createElement('div');
    frame.className = 'frame';
    const img = document.createElement('img');
    img.alt = chart.title + (scheme ? ` (${scheme})` : '');
    img.width = width;
    img.height = HEIGHT;
    img.decoding = 'async';
    img.src = url;
    img.addEventListener('load', () => { figure.dataset.ready = '1'; }, { once: true });
    const cursor = document.createElement('div');
    cursor.className = 'cursor';
    cursor.setAttribute('aria-hidden', 'true');
    frame.append(img, cursor);
    const caption = document.createElement('figcaption');
    const title = document.createElement('span');
    title.textContent = img.alt;
    const name = `${signal}${scheme ? '-' + scheme : ''}`;
    const svgButton = document.createElement('button');
    svgButton.type = 'button';
    svgButton.textContent = 'SVG';
    svgButton.setAttribute('aria-label', `Download ${img.alt} as SVG`);
    svgButton.addEventListener('click', () => download(blob, `${name}.svg`));
    const pngButton = document.createElement('button');
    pngButton.type = 'button';
    pngButton.textContent = 'PNG';
    pngButton.setAttribute('aria-label', `Download ${img.alt} as PNG`);
    pngButton.addEventListener('click', () => downloadPng(blob, width, HEIGHT, `${name}.png`).catch((e) => this.onError(`PNG export: ${e.message}`)));
    caption.append(title, svgButton, pngButton);
    figure.append(frame, caption);
    this.container.append(figure);
    const area = { left: chart.left, right: chart.right, top: chart.top, bottom: chart.bottom, t0: chart.t0, t1: chart.t1 };
    this.items.push({ img, cursor, area, width });
  }

  /** Moves the time cursor of every chart to `t`. */
  setCursor(t) {
    for (const { img, cursor, area, width } of this.items) {
      const scale = (img.clientWidth || width) / width;
      const f = Math.min(1, Math.max(0, (t - area.t0) / (area.t1 - area.t0 || 1)));
      cursor.style.left = `${(area.left + f * (area.right - area.left)) * scale}px`;
      cursor.style.top = `${area.top * scale}px`;
      cursor.style.height = `${(area.bottom - area.top) * scale}px`;
    }
  }
}

export { download };
