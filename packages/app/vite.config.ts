import { defineConfig } from 'vite';

export default defineConfig({
  server: { host: 'localhost', port: 5173, strictPort: false },
  // The demo scene lives in the repository's examples/ folder, outside this package.
  assetsInclude: ['**/*.flipbook3d'],
});
