import { defineConfig } from 'vite';

export default defineConfig({
  server: { host: 'localhost', port: 5173, strictPort: false },
  // The demo scene lives in the repository's examples/ folder, outside this package.
  assetsInclude: ['**/*.flipbook3d'],
  // three.js alone is about 600 kB minified: it gets its own chunk (cached across app updates),
  // so neither chunk passes the limit.
  build: {
    chunkSizeWarningLimit: 900,
    rolldownOptions: { output: { codeSplitting: { groups: [{ name: 'three', test: /node_modules[\\/]three[\\/]/ }] } } },
  },
});
