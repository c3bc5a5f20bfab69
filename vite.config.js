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

export default defineConfig({
  root: 'web',
  publicDir: '../public',
  base: './',
  // three.js alone is about 550 kB minified.
  build: { outDir: '../dist', emptyOutDir: true, target: 'es2022', chunkSizeWarningLimit: 900 },
  worker: { format: 'es' },
  server: { headers: { 'Content-Security-Policy': contentSecurityPolicy } },
  preview: { headers: { 'Content-Security-Policy': contentSecurityPolicy } },
});
