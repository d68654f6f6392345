import { defineConfig } from 'vite';

export default defineConfig({
  server: { host: 'localhost', port: 5173, strictPort: false },
  // The demo scene lives in the repository's examples/ folder, outside this package.
  assetsInclude: ['**/*.flipbook3d'],
  // three.js alone is about 600 kB minified; one bundle of ~700 kB (180 kB gzipped) loads once.
  build: { chunkSizeWarningLimit: 900 },
});
