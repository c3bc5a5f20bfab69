import { createHash } from 'node:crypto';
import { readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join, relative, sep } from 'node:path';
import { defineConfig } from 'vite';
import { demoAnalysisJson } from './scripts/demo-analysis.mjs';

// Nothing may be requested from another origin: the page, its worker and the wasm are all ours.
// 'wasm-unsafe-eval' lets the worker compile the module (no other eval); blob: covers downloads
// of exports. A static host sends no headers, so the page carries this policy itself (a meta tag,
// added below); the dev and preview servers send it as a header too.
const contentSecurityPolicy = [
  "default-src 'self'",
  "script-src 'self' 'wasm-unsafe-eval'",
  "worker-src 'self' blob:",
  "style-src 'self' 'unsafe-inline'",
  "img-src 'self' data: blob:",
  "media-src 'self' blob:",
  "connect-src 'self'",
  "manifest-src 'self'",
  "object-src 'none'",
  "base-uri 'none'",
  "form-action 'none'",
].join('; ');

// Cross-origin isolation gives the worker a SharedArrayBuffer, through which the page cancels a
// running fit at its next iteration (without it, as on a static host, cancelling restarts the worker).
const headers = {
  'Content-Security-Policy': contentSecurityPolicy,
  'Cross-Origin-Opener-Policy': 'same-origin',
  'Cross-Origin-Embedder-Policy': 'require-corp',
};

// The page's static-deploy parts: the CSP meta tag, the web app manifest and the offline module
// (web/offline.js, bundled like main.js).
const staticDeployHead = {
  name: 'static-deploy-head',
  transformIndexHtml: {
    order: 'pre',
    handler: (html) =>
      html.replace(
        '<meta charset="utf-8">',
        `<meta charset="utf-8">\n  <meta http-equiv="Content-Security-Policy" content="${contentSecurityPolicy}">\n` +
          '  <link rel="manifest" href="./manifest.webmanifest">\n  <script type="module" src="./offline.js"></script>',
      ),
  },
};

// dist/precache.json: every file of the build (the service worker stores them all on its first
// visit) and a version, the hash of their contents, by which it tells a new build.
const precacheManifest = {
  name: 'precache-manifest',
  apply: 'build',
  writeBundle({ dir }) {
    const files = [];
    const walk = (folder) => {
      for (const entry of readdirSync(folder, { withFileTypes: true })) {
        const path = join(folder, entry.name);
        if (entry.isDirectory()) walk(path);
        else files.push(relative(dir, path).split(sep).join('/'));
      }
    };
    walk(dir);
    const listed = files.filter((f) => f !== 'precache.json' && f !== 'sw.js').sort();
    const hash = createHash('sha256');
    for (const file of listed) hash.update(file).update(readFileSync(join(dir, file)));
    const version = hash.digest('hex').slice(0, 16);
    writeFileSync(join(dir, 'precache.json'), `${JSON.stringify({ version, files: ['./', ...listed] }, null, 1)}\n`);
  },
};

// dist/demo-analysis.json: the demo corpus's default analysis, computed with the built wasm under
// Node (scripts/demo-analysis.mjs; once per wasm build, then read from build/demo-analysis/), so a
// first visit has working sliders at once. Without a wasm build the page simply has none.
const shippedDemoAnalysis = {
  name: 'shipped-demo-analysis',
  apply: 'build',
  async generateBundle() {
    const started = performance.now();
    const { text, reason, cached } = await demoAnalysisJson({ log: (line) => this.info(line) });
    if (!text) {
      this.warn(`no demo-analysis.json: ${reason}`);
      return;
    }
    this.emitFile({ type: 'asset', fileName: 'demo-analysis.json', source: text });
    if (!cached) this.info(`demo-analysis.json computed in ${((performance.now() - started) / 1000).toFixed(1)} s`);
  },
};

export default defineConfig({
  root: 'web',
  publicDir: '../public',
  base: './',
  plugins: [staticDeployHead, shippedDemoAnalysis, precacheManifest],
  // three.js alone is about 550 kB minified: it and the plots' libraries (Observable Plot, d3) are
  // chunks of their own, loaded beside the app's code and cached across its updates.
  build: {
    outDir: '../dist', emptyOutDir: true, target: 'es2022', chunkSizeWarningLimit: 900,
    rolldownOptions: {
      output: {
        codeSplitting: {
          groups: [
            { name: 'three', test: /node_modules[\\/]three[\\/]build[\\/]/ },
            { name: 'plot', test: /node_modules[\\/](@observablehq|d3-[a-z-]+|isoformat|interval-tree-1d|binary-search-bounds)[\\/]/ },
          ],
        },
      },
    },
  },
  worker: { format: 'es' },
  server: { headers },
  preview: { headers },
});
