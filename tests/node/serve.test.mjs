// The static server (scripts/serve.mjs): gzip or brotli when the client accepts
// it, identity when not, Vary on every compressible answer, the `.br`/`.gz` copies
// `npm run build` writes, and the cache headers of hashed and plain names.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { request } from 'node:http';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { brotliDecompressSync, gunzipSync, gzipSync } from 'node:zlib';
import { serve, negotiate } from '../../scripts/serve.mjs';
import { repo } from './wasm.mjs';

let server, port, site;

/** GETs `path` with `headers`: { status, headers, body } with the body as sent. */
function get(path, headers = {}, at = port) {
  return new Promise((ok, fail) => {
    request({ host: '127.0.0.1', port: at, path, headers }, (res) => {
      const parts = [];
      res.on('data', (d) => parts.push(d));
      res.on('end', () => ok({ status: res.statusCode, headers: res.headers, body: Buffer.concat(parts) }));
    }).on('error', fail).end();
  });
}

const decode = { br: brotliDecompressSync, gzip: gunzipSync };

before(async () => {
  server = await serve(join(repo, 'www'), 0);
  port = server.address().port;
  site = mkdtempSync(join(tmpdir(), 'els-serve-'));
});
after(() => {
  server.close();
  rmSync(site, { recursive: true, force: true });
});

test('the module, a script and the page go out in the encoding the client accepts', async () => {
  for (const path of ['/pkg/els_playground_bg.wasm', '/js/main.js', '/']) {
    const file = readFileSync(join(repo, 'www', path === '/' ? 'index.html' : path));
    for (const [accept, encoding] of [['gzip, deflate, br', 'br'], ['gzip', 'gzip'], ['br;q=0.5, gzip', 'gzip'], ['', undefined], ['identity', undefined], ['gzip;q=0, br;q=0', undefined]]) {
      const res = await get(path, { 'accept-encoding': accept });
      assert.equal(res.status, 200);
      assert.equal(res.headers['content-encoding'], encoding, `${path} for "${accept}"`);
      assert.equal(res.headers.vary, 'Accept-Encoding', `${path} for "${accept}"`);
      assert.equal(Number(res.headers['content-length']), res.body.length);
      const body = encoding ? decode[encoding](res.body) : res.body;
      assert.ok(body.equals(file), `${path} for "${accept}" decompresses to the file`);
      if (encoding) assert.ok(res.body.length < file.length / 2, `${path} in ${encoding}: ${res.body.length} of ${file.length} B`);
    }
  }
});

test('Accept-Encoding is read with its q-values and *', () => {
  assert.equal(negotiate('gzip, deflate, br, zstd'), 'br');
  assert.equal(negotiate('br;q=0.2, gzip;q=0.8'), 'gzip');
  assert.equal(negotiate('*'), 'br');
  assert.equal(negotiate('*;q=0.5, br;q=0'), 'gzip');
  assert.equal(negotiate('deflate'), null);
  assert.equal(negotiate(undefined), null);
});

test('an image is not compressed again, and a missing file is 404', async () => {
  writeFileSync(join(site, 'a.png'), Buffer.alloc(4000));
  const local = await serve(site, 0);
  try {
    const at = local.address().port;
    const png = await get('/a.png', { 'accept-encoding': 'gzip, br' }, at);
    assert.equal(png.headers['content-encoding'], undefined);
    assert.equal(png.headers.vary, undefined);
    assert.equal(png.body.length, 4000);
    assert.equal((await get('/none.js', {}, at)).status, 404);
  } finally {
    local.close();
  }
});

test('a copy npm run build wrote beside a file is served, a stale one is not', async () => {
  writeFileSync(join(site, 'b.js'), 'export const b = 1;\n'.repeat(50));
  // A copy that differs from the file shows which of the two was sent.
  writeFileSync(join(site, 'b.js.gz'), gzipSync('// the precompressed copy\n'));
  writeFileSync(join(site, 'c.js.gz'), gzipSync('// stale\n'));
  await new Promise((ok) => setTimeout(ok, 20));
  writeFileSync(join(site, 'c.js'), 'export const c = 1;\n'.repeat(50));
  const local = await serve(site, 0);
  try {
    const at = local.address().port;
    const b = await get('/b.js', { 'accept-encoding': 'gzip' }, at);
    assert.equal(gunzipSync(b.body).toString(), '// the precompressed copy\n');
    const c = await get('/c.js', { 'accept-encoding': 'gzip' }, at);
    assert.equal(gunzipSync(c.body).toString(), 'export const c = 1;\n'.repeat(50));
  } finally {
    local.close();
  }
});

test('a hashed name is immutable, a plain one is revalidated by its ETag', async () => {
  writeFileSync(join(site, 'm.0123456789abcdef.wasm'), Buffer.from([0, 97, 115, 109, 1, 0, 0, 0]));
  writeFileSync(join(site, 'index.html'), '<!DOCTYPE html><title>t</title>\n');
  const local = await serve(site, 0);
  try {
    const at = local.address().port;
    const hashed = await get('/m.0123456789abcdef.wasm', {}, at);
    assert.equal(hashed.headers['cache-control'], 'public, max-age=31536000, immutable');
    const page = await get('/', { 'accept-encoding': 'gzip' }, at);
    assert.equal(page.headers['cache-control'], 'no-cache');
    const again = await get('/', { 'accept-encoding': 'gzip', 'if-none-match': page.headers.etag }, at);
    assert.equal(again.status, 304);
    assert.equal(again.body.length, 0);
    // Another encoding is another representation, with its own tag.
    const plain = await get('/', { 'if-none-match': page.headers.etag }, at);
    assert.equal(plain.status, 200);
  } finally {
    local.close();
  }
});
