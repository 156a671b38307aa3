// The page's sources never build HTML from strings, and its policy forbids inline
// script: what a permalink, a file or a run holds can only ever become text.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, readdirSync } from 'node:fs';
import { repo } from './wasm.mjs';

test('no HTML sinks in the page scripts and the course packages\' launchers', () => {
  const sinks = ['innerHTML', 'outerHTML', 'insertAdjacentHTML', 'document.write', 'eval(', 'new Function', 'setAttribute(\'on', 'srcdoc'];
  for (const dir of [`${repo}www/js/`, `${repo}course/`]) {
    for (const file of readdirSync(dir).filter((f) => f.endsWith('.js'))) {
      const text = readFileSync(dir + file, 'utf8');
      for (const sink of sinks) assert.ok(!text.includes(sink), `${file} uses ${sink}`);
    }
  }
});

test('the content security policy allows no inline script and no foreign origin', () => {
  const html = readFileSync(`${repo}www/index.html`, 'utf8');
  const csp = html.match(/http-equiv="Content-Security-Policy"\s+content="([^"]+)"/)[1];
  const directives = Object.fromEntries(csp.split(';').map((d) => d.trim().split(/\s+/)).map(([k, ...v]) => [k, v]));
  assert.deepEqual(directives['script-src'], ["'self'", "'wasm-unsafe-eval'"]);
  assert.deepEqual(directives['default-src'], ["'self'"]);
  assert.deepEqual(directives['object-src'], ["'none'"]);
  for (const [k, v] of Object.entries(directives)) {
    assert.ok(!v.some((s) => /^https?:|^\*$/.test(s)), `${k} allows a foreign origin`);
  }
  assert.ok(!/<script(?![^>]*\bsrc=)[^>]*>/.test(html), 'no inline <script>');
  assert.ok(!/\son[a-z]+=/.test(html), 'no inline event handlers');
});

test('the page restates none of the limits, menus and words the module exports', () => {
  // Each of these was once a copy in the page of a fact the module holds; the page
  // now reads it from `forms()`, `mapAxes()`, `schemes()`, `plants()` or a handle.
  const copies = [
    [/\bMAX_(RUNS|SEEDS?|POINTS)\b/, 'a form limit'],
    [/\b(METRICS|GROUPS|LAWS)\s*=\s*\[/, 'a menu'],
    [/'e0\/kappa'/, 'the derived map axis'],
    [/\b(20_000|100_000)\b/, 'the rate-study range'],
    [/max:\s*(256|1000|100)\b/, 'a form limit'],
    [/i \* ny \+ j/, 'the order of a map\'s cells'],
    [/'ran to the end'|`stopped at/, 'a status in words'],
    [/['"`]digital\.ts['"`]|\b0\.001\b|1e-3\b/, 'the sampled view\'s field or period'],
    [/Sample the controllers|continuous time['"`]/, 'the sampled view\'s words'],
  ];
  const dir = `${repo}www/js/`;
  for (const file of readdirSync(dir)) {
    const text = readFileSync(dir + file, 'utf8');
    for (const [pattern, what] of copies) assert.ok(!pattern.test(text), `${file} restates ${what}: ${text.match(pattern)?.[0]}`);
  }
});
