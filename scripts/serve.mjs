// A small static server for the playground: www/ at the root, plus the presets
// (/scenarios/) and the docs (/docs/) from the repository. Used by `npm start` and
// by the browser tests; `serve(root, port)` is importable.
import { createServer } from 'node:http';
import { readFile, stat } from 'node:fs/promises';
import { extname, join, normalize, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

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

/** Maps a URL path to a file under one of the served folders, or null. */
function locate(root, urlPath) {
  const mounts = [['/scenarios/', join(repo, 'scenarios')], ['/docs/', join(repo, 'docs')], ['/', root]];
  for (const [prefix, dir] of mounts) {
    if (urlPath.startsWith(prefix)) {
      const rel = normalize(decodeURIComponent(urlPath.slice(prefix.length)) || 'index.html');
      if (rel.startsWith('..')) return null;
      return join(dir, rel);
    }
  }
  return null;
}

export function serve(root = join(repo, 'www'), port = 8080, host = '127.0.0.1') {
  const server = createServer(async (req, res) => {
    try {
      const url = new URL(req.url, 'http://localhost');
      let file = locate(root, url.pathname);
      if (file && (await stat(file)).isDirectory()) file = join(file, 'index.html');
      const body = await readFile(file);
      res.writeHead(200, { 'content-type': TYPES[extname(file)] ?? 'application/octet-stream', 'cache-control': 'no-cache' });
      res.end(body);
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
