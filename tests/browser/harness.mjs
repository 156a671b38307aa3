// Shared set-up for the browser tests: the static server in-process, headless
// Debian chromium through playwright-core, and pages that fail on console errors.
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { serve } from '../../scripts/serve.mjs';

export const repo = fileURLToPath(new URL('../..', import.meta.url));
export const artifacts = join(repo, 'artifacts');

const CHROMIUM_ARGS = [
  '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
];

// One server and one chromium, shared by every `start()` that is open at the same
// time and stopped when the last of them closes; each `start()` gets a fresh browser
// context of its own. suite.mjs holds them open across every file it runs.
let shared = null;
let users = 0;

function launch() {
  return (async () => {
    mkdirSync(artifacts, { recursive: true });
    const server = await serve(join(repo, 'www'), 0);
    const browser = await chromium.launch({
      executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
      headless: true,
      args: CHROMIUM_ARGS,
    });
    return { server, browser, base: `http://127.0.0.1:${server.address().port}/` };
  })();
}

async function release() {
  users -= 1;
  if (users > 0 || !shared) return;
  const { server, browser } = await shared;
  shared = null;
  await browser.close();
  server.close();
}

/** Keeps the shared server and browser open until the returned function is called. */
export function holdBrowser() {
  users += 1;
  return release;
}

/** A fresh browser context on the shared server and chromium; `options` add to
 *  its own (`{ bypassCSP: true }` lets a test fetch a picture's blob URL). */
export async function start(options = {}) {
  users += 1;
  shared ??= launch();
  const { browser, base } = await shared;
  const context = await browser.newContext({ viewport: { width: 1400, height: 1000 }, acceptDownloads: true, ...options });
  const close = async () => {
    await context.close();
    await release();
  };
  return { base, context, close };
}

/** A new page that records console errors and page errors in `page.errors`. */
export async function openPage(context, url) {
  const page = await context.newPage();
  page.errors = [];
  page.on('console', (m) => { if (m.type() === 'error') page.errors.push(m.text()); });
  page.on('pageerror', (e) => page.errors.push(e.message));
  if (url) {
    await page.goto(url);
    await finished(page, 0);
  }
  return page;
}

/** A parent page on another origin than the playground's (localhost for
 *  127.0.0.1) framing it at `query` in the browser context of `env` (a `start()`),
 *  with the frame's events in `window.events` and its console errors in
 *  `parent.errors`; resolves once the frame's first run has finished. */
export async function openParent(env, query) {
  const parent = await env.context.newPage();
  // The frame's console errors (the parent's own page is a 404, with no favicon).
  parent.errors = [];
  parent.on('console', (m) => { if (m.type() === 'error' && m.location().url.startsWith(env.base)) parent.errors.push(m.text()); });
  parent.on('pageerror', (e) => parent.errors.push(e.message));
  await parent.goto(`${env.base.replace('127.0.0.1', 'localhost')}docs/`).catch(() => {});
  const src = `${env.base}?${query}`;
  await parent.evaluate((src) => {
    window.events = [];
    window.addEventListener('message', (e) => { if (e.data?.type) window.events.push({ origin: e.origin, ...e.data }); });
    const frame = document.createElement('iframe');
    Object.assign(frame, { src, width: '1000', height: '800' });
    document.body.append(frame);
    window.send = (m) => frame.contentWindow.postMessage(m, new URL(src).origin);
  }, src);
  const api = {
    parent,
    count: () => parent.evaluate(() => window.events.length),
    waitFor: (type, after = 0) => parent.waitForFunction(([t, n]) => window.events.slice(n).find((e) => e.type === t), [type, after], { timeout: 120_000 }).then((h) => h.jsonValue()),
    since: (type, after) => parent.evaluate(([t, n]) => window.events.slice(n).filter((e) => e.type === t), [type, after]),
    send: (m) => parent.evaluate((m) => window.send(m), m),
    async state() {
      const n = await api.count();
      await api.send({ type: 'els-playground:get-state', id: n });
      return parent.waitForFunction((k) => window.events.find((e) => e.type === 'els-playground:state' && e.id === k), n).then((h) => h.jsonValue());
    },
    /** Does `act` and waits for the run it starts to finish. */
    async run(act) {
      const n = await api.count();
      await act();
      return api.waitFor('els-playground:run-finished', n);
    },
  };
  await api.waitFor('els-playground:ready');
  await api.waitFor('els-playground:run-finished');
  api.frame = parent.frames().find((f) => f.url().startsWith(env.base));
  return api;
}

/** Waits until the page has finished more than `after` runs. */
export async function finished(page, after) {
  await page.waitForFunction((n) => document.body.dataset.state === 'done' && (window.__els?.runs ?? 0) > n, after, { timeout: 120_000 });
  return page.evaluate(() => window.__els);
}

export const runs = (page) => page.evaluate(() => window.__els?.runs ?? 0);

export const metricsText = (page) => page.locator('#metrics').innerText();

/** Types `text` into the input(s) of the field at `path` (per-joint: "a,b"). */
export async function setField(page, path, text) {
  const field = page.locator(`.field[data-path="${path}"]`);
  await field.evaluate((f) => { f.closest('details').open = true; });
  const inputs = field.locator('input[type=text]');
  const parts = text.split(',');
  for (let i = 0; i < parts.length; i++) await inputs.nth(i).fill(parts[i]);
}

/** Pixels in the plot image close to `hex`, counted on a canvas. */
export function colourCounts(page, figureSelector, hexes) {
  return page.locator(figureSelector).evaluate((figure, colours) => {
    const img = figure.querySelector('img');
    const c = document.createElement('canvas');
    c.width = img.naturalWidth;
    c.height = img.naturalHeight;
    const ctx = c.getContext('2d');
    ctx.drawImage(img, 0, 0);
    const data = ctx.getImageData(0, 0, c.width, c.height).data;
    const rgb = colours.map((h) => [1, 3, 5].map((i) => parseInt(h.slice(i, i + 2), 16)));
    const counts = rgb.map(() => 0);
    for (let p = 0; p < data.length; p += 4) {
      rgb.forEach(([r, g, b], k) => {
        if (Math.abs(data[p] - r) < 24 && Math.abs(data[p + 1] - g) < 24 && Math.abs(data[p + 2] - b) < 24) counts[k] += 1;
      });
    }
    return counts;
  }, hexes);
}
