// A small static server for the playground: www/ at the root, plus the presets
// (/scenarios/), the lessons (/lessons/) and the docs (/docs/) from the repository. Used by `npm start` and
// by the browser tests; `serve(root, port)` is importable.
//
// Text and WASM go out gzip- or brotli-compressed when the client accepts it
// (Accept-Encoding, with its q-values), each file compressed once per version (by
// path, size and mtime) or read from the `.br`/`.gz` beside it that `npm run build`
// writes. A file named by its content hash (`name.<16 hex>.ext`, the modules in
// dist/) is cached for a year as immutable; everything else is revalidated on
// every use (no-cache, with an ETag).
import { createServer } from 'node:http';
import { readFile, stat } from 'node:fs/promises';
import { extname, join, normalize, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { promisify } from 'node:util';
import { brotliCompress, constants, gzip } from 'node:zlib';

const repo = resolve(fileURLToPath(import.meta.url), '../..');
const TYPES = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json; charset=utf-8',
  '.wasm': 'application/wasm',
  '.svg': 'image/svg+xml',
  '.png': 'image/png',
  '.md': 'text/plain; charset=utf-8',
  '.csv': 'text/csv; charset=utf-8',
};

/** The types worth compressing (PNG already is). */
export const COMPRESSIBLE = new Set(['.html', '.js', '.mjs', '.css', '.json', '.wasm', '.svg', '.md', '.csv']);

/** A name that carries its content's hash: such a file never changes. */
const HASHED = /\.[0-9a-f]{16}\.[a-z]+$/;

/** The encodings this server makes, in its order of preference, with the file
 *  suffix `npm run build` gives their precompressed copies. Brotli on the fly at
 *  quality 5 (the build uses 11: a few seconds for the module, once). */
const ENCODINGS = [
  ['br', '.br', promisify(brotliCompress), { params: { [constants.BROTLI_PARAM_QUALITY]: 5 } }],
  ['gzip', '.gz', promisify(gzip), { level: 9 }],
];

/**
 * The encoding to answer an Accept-Encoding header with: 'br', 'gzip' or null
 * (identity). The highest q wins, brotli before gzip at equal q; `*` stands for
 * any coding not named; q=0 refuses.
 */
export function negotiate(header) {
  const q = new Map();
  for (const part of String(header ?? '').split(',')) {
    const [name, ...params] = part.trim().toLowerCase().split(';');
    if (!name) continue;
    const qp = params.map((p) => p.trim()).find((p) => p.startsWith('q='));
    const value = qp ? Number(qp.slice(2)) : 1;
    q.set(name, Number.isFinite(value) ? value : 0);
  }
  let best = null;
  let bestQ = 0;
  for (const [name] of ENCODINGS) {
    const v = q.get(name) ?? q.get('*') ?? 0;
    if (v > bestQ) [best, bestQ] = [name, v];
  }
  return best;
}

/** The repository's folders served beside the root, by URL prefix. */
const REPO_FOLDERS = [['/scenarios/', join(repo, 'scenarios')], ['/lessons/', join(repo, 'lessons')], ['/docs/', join(repo, 'docs')]];

/** Maps a URL path to a file under one of the served folders, or null. */
function locate(root, urlPath, folders) {
  for (const [prefix, dir] of [...folders, ['/', root]]) {
    if (urlPath.startsWith(prefix)) {
      const rel = normalize(decodeURIComponent(urlPath.slice(prefix.length)) || 'index.html');
      if (rel.startsWith('..')) return null;
      return join(dir, rel);
    }
  }
  return null;
}

/** Compressed bodies by encoding, path, size and mtime: each version compressed once. */
const compressed = new Map();

/** The body of `file` (stat `info`) in `encoding`: its precompressed copy when one
 *  at least as new sits beside it, else compressed now (once). */
function encodedBody(file, info, encoding) {
  const [, suffix, compress, options] = ENCODINGS.find(([name]) => name === encoding);
  const key = `${encoding} ${file} ${info.size} ${info.mtimeMs}`;
  if (!compressed.has(key)) {
    const made = stat(file + suffix)
      .then((copy) => (copy.mtimeMs >= info.mtimeMs ? readFile(file + suffix) : Promise.reject(new Error('stale'))))
      .catch(() => readFile(file).then((raw) => compress(raw, options)));
    made.catch(() => compressed.delete(key));
    compressed.set(key, made);
  }
  return compressed.get(key);
}

/** Serves `root` on `port`, with the repository's presets, lessons and docs beside
 *  it unless `folders` is false (a built site, such as a course package's, holds its
 *  own). */
export function serve(root = join(repo, 'www'), port = 8080, host = '127.0.0.1', folders = true) {
  const server = createServer(async (req, res) => {
    try {
      const url = new URL(req.url, 'http://localhost');
      let file = locate(root, url.pathname, folders ? REPO_FOLDERS : []);
      let info = await stat(file);
      if (info.isDirectory()) {
        file = join(file, 'index.html');
        info = await stat(file);
      }
      const ext = extname(file);
      const headers = {
        'content-type': TYPES[ext] ?? 'application/octet-stream',
        'cache-control': HASHED.test(file) ? 'public, max-age=31536000, immutable' : 'no-cache',
      };
      const encoding = COMPRESSIBLE.has(ext) ? negotiate(req.headers['accept-encoding']) : null;
      if (COMPRESSIBLE.has(ext)) headers.vary = 'Accept-Encoding';
      headers.etag = `"${info.size.toString(36)}-${Math.floor(info.mtimeMs).toString(36)}${encoding ? '-' + encoding : ''}"`;
      if (req.headers['if-none-match'] === headers.etag) {
        res.writeHead(304, headers);
        res.end();
        return;
      }
      const body = encoding ? await encodedBody(file, info, encoding) : await readFile(file);
      if (encoding) headers['content-encoding'] = encoding;
      headers['content-length'] = body.length;
      // Set one by one, so that a listener on the server can read them (getHeader).
      for (const [name, value] of Object.entries(headers)) res.setHeader(name, value);
      res.writeHead(200);
      res.end(req.method === 'HEAD' ? undefined : body);
    } catch {
      res.writeHead(404, { 'content-type': 'text/plain; charset=utf-8' });
      res.end('not found');
    }
  });
  return new Promise((ok, fail) => {
    server.once('error', fail);
    server.listen(port, host, () => ok(server));
  });
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  const port = Number(process.env.PORT ?? 8080);
  const root = process.argv[2] ? resolve(process.argv[2]) : join(repo, 'www');
  serve(root, port).then(
    () => console.log(`ELS playground: http://127.0.0.1:${port}/  (serving ${root}; Ctrl-C stops)`),
    (e) => { console.error(`cannot serve on port ${port}: ${e.message}`); process.exit(1); },
  );
}
