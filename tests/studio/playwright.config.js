// Playwright configuration of the studio's end-to-end tests. run-e2e.sh starts
// `spatialcot studio` and sets STUDIO_URL; the browser is Debian's Chromium (never a downloaded one).
const path = require('path');
const { defineConfig } = require('@playwright/test');

if (!process.env.STUDIO_URL) {
  throw new Error('STUDIO_URL is not set: run the tests with tests/studio/run-e2e.sh path/to/spatialcot');
}

module.exports = defineConfig({
  testDir: __dirname,
  testMatch: '*.spec.js',
  timeout: 120_000,
  expect: { timeout: 20_000 },
  workers: Number(process.env.STUDIO_WORKERS || 2),
  retries: 0,
  forbidOnly: true,
  reporter: [['list']],
  outputDir: process.env.STUDIO_OUTPUT_DIR || path.join(__dirname, 'test-results'),
  use: {
    baseURL: process.env.STUDIO_URL,
    viewport: { width: 1400, height: 1000 },
    trace: 'retain-on-failure',
    launchOptions: {
      executablePath: process.env.STUDIO_CHROMIUM || '/usr/bin/chromium',
      // Without the background-networking flags Chromium's own connections are refused on a closed
      // network and page loads stall.
      args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
             '--disable-background-networking', '--disable-component-update', '--disable-sync'],
    },
  },
});
