// Vite builds the static site web_demo/dist/ (index.html + assets, including the .wasm) that any
// static server can serve; `base: './'` keeps every URL relative so dist/ works from any path.
import { defineConfig } from 'vite';

export default defineConfig({
  base: './',
  build: {
    outDir: 'dist',
    emptyOutDir: true,
    target: 'es2022',
    assetsInlineLimit: 0,   // never inline the .wasm (or later data/models) as base64
    chunkSizeWarningLimit: 2048,
  },
  worker: { format: 'es' },
  server: { host: '127.0.0.1' },
  preview: { host: '127.0.0.1' },
});
