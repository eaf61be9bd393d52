// Helpers of the studio's end-to-end tests: the API's own answers, to compare the page with.
const fs = require('fs');
const path = require('path');
const { expect } = require('@playwright/test');

const TERMINAL = ['done', 'cancelled', 'failed'];

/** POSTs JSON and returns the parsed answer, failing the test on an error status. */
async function post(request, url, body, status = 200) {
  const res = await request.post(url, { data: body });
  const text = await res.text();
  expect(res.status(), `${url}: ${text.slice(0, 300)}`).toBe(status);
  return JSON.parse(text);
}

/** Parses a text/event-stream body into [{event, data}] (data parsed as JSON). */
function parseEvents(text) {
  const out = [];
  for (const block of text.split(/\r?\n\r?\n/)) {
    let event = 'message';
    const data = [];
    for (const line of block.split(/\r?\n/)) {
      if (line.startsWith(':')) continue;
      const m = /^([^:]*):? ?(.*)$/.exec(line);
      if (!m || !m[1]) continue;
      if (m[1] === 'event') event = m[2];
      else if (m[1] === 'data') data.push(m[2]);
    }
    if (data.length) out.push({ event, data: JSON.parse(data.join('\n')) });
  }
  return out;
}

/** Waits until the job is over (GET /api/jobs/ID), then reads all its events. */
async function jobEvents(request, job, timeoutMs = 90_000) {
  const t0 = Date.now();
  for (;;) {
    const res = await request.get(`/api/jobs/${job}`);
    expect(res.status()).toBe(200);
    const st = await res.json();
    if (TERMINAL.includes(st.state)) break;
    if (Date.now() - t0 > timeoutMs) throw new Error(`job ${job} still ${st.state} after ${timeoutMs} ms`);
    await new Promise((r) => setTimeout(r, 200));
  }
  const res = await request.get(`/api/jobs/${job}/events`);
  expect(res.status()).toBe(200);
  expect(res.headers()['content-type']).toContain('text/event-stream');
  return parseEvents(await res.text());
}

/** Where the screenshots of the views go: $STUDIO_SCREENSHOTS (docs/images) or the test's output. */
function screenshotPath(testInfo, name) {
  const dir = process.env.STUDIO_SCREENSHOTS;
  if (!dir) return testInfo.outputPath(name);
  fs.mkdirSync(dir, { recursive: true });
  return path.join(dir, name);
}

/** Reads a download of the page as JSON. */
async function downloadJson(download) {
  const file = await download.path();
  return JSON.parse(fs.readFileSync(file, 'utf8'));
}

/** Fails the test on any uncaught error of the page. */
function watchPageErrors(page) {
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  return errors;
}

module.exports = { post, parseEvents, jobEvents, screenshotPath, downloadJson, watchPageErrors, TERMINAL };
