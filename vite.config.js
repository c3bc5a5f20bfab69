import { defineConfig } from 'vite';

// Nothing may be requested from another origin: the page, its worker and the wasm are all ours.
// 'wasm-unsafe-eval' lets the worker compile the module; blob: covers downloads of exports.
const contentSecurityPolicy = [
  "default-src 'self'",
  "script-src 'self' 'wasm-unsafe-eval'",
  "worker-src 'self' blob:",
  "style-src 'self' 'unsafe-inline'",
  "img-src 'self' data: blob:",
  "media-src 'self' blob:",
  "connect-src 'self'",
  "object-src 'none'",
  "base-uri 'none'",
  "form-action 'none'",
].join('; ');

// Cross-origin isolation gives the worker a SharedArrayBuffer, through which the page cancels a
// running fit at its next iteration (without it, cancelling restarts the worker).
const headers = {
  'Content-Security-Policy': contentSecurityPolicy,
  'Cross-Origin-Opener-Policy': 'same-origin',
  'Cross-Origin-Embedder-Policy': 'require-corp',
};

export default defineConfig({
  root: 'web',
  publicDir: '../public',
  base: './',
  // three.js alone is about 550 kB minified.
  build: { outDir: '../dist', emptyOutDir: true, target: 'es2022', chunkSizeWarningLimit: 900 },
  worker: { format: 'es' },
  server: { headers },
  preview: { headers },
});
