// A plain static file server, as a static host is: files of one folder under a sub-path
// (e.g. http://127.0.0.1:PORT/some/sub/path/), a Content-Type by extension and no other headers
// (no CSP, no cross-origin isolation). `root` may be swapped while it runs (a new deploy).
import { createServer } from 'node:http';
import { readFile } from 'node:fs/promises';
import { extname, join, normalize } from 'node:path';

const types = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript',
  '.mjs': 'text/javascript',
  '.css': 'text/css',
  '.json': 'application/json',
  '.webmanifest': 'application/manifest+json',
  '.wasm': 'application/wasm',
  '.svg': 'image/svg+xml',
  '.png': 'image/png',
};

export async function startStaticServer(root, prefix = '/') {
  const state = { root, requests: [] };
  const server = createServer(async (request, response) => {
    const path = decodeURIComponent(new URL(request.url, 'http://x').pathname);
    state.requests.push(path);
    if (!path.startsWith(prefix)) {
      response.writeHead(404).end();
      return;
    }
    let file = normalize(join(state.root, path.slice(prefix.length)));
    if (!file.startsWith(normalize(state.root))) {
      response.writeHead(403).end();
      return;
    }
    if (path.endsWith('/')) file = join(file, 'index.html');
    try {
      const body = await readFile(file);
      response.writeHead(200, { 'Content-Type': types[extname(file)] ?? 'application/octet-stream' }).end(body);
    } catch {
      response.writeHead(404).end();
    }
  });
  await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
  const url = `http://127.0.0.1:${server.address().port}${prefix}`;
  return {
    url,
    requests: state.requests,
    setRoot: (next) => (state.root = next),
    stop: () => new Promise((resolve) => server.close(resolve)),
  };
}
