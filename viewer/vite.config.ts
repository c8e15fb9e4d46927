// The page is built into the Python package (python/spherebody/viewer/page), with fixed
// names so that the server and `export-html` can find and inline it.
import { defineConfig } from "vitest/config";

export default defineConfig({
  base: "./",
  build: {
    outDir: "../python/spherebody/viewer/page",
    emptyOutDir: true,
    assetsInlineLimit: 0,
    modulePreload: false,
    chunkSizeWarningLimit: 2000,
    rollupOptions: {
      output: { entryFileNames: "assets/viewer.js", chunkFileNames: "assets/[name].js", assetFileNames: "assets/[name][extname]" },
    },
  },
  test: { include: ["test/**/*.test.ts"], environment: "node" },
});
