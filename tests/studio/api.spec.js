// The JSON API's answers to bad requests (docs/studio.md, "Errors"): status, code, and a message.
const { test, expect } = require('@playwright/test');
const { post, jobEvents, watchPageErrors } = require('./helpers');

/** Checks an error answer: the status and {"error": {"code", "message"}} with a message to act on. */
async function expectError(res, status, code) {
  const text = await res.text();
  expect(res.status(), text.slice(0, 300)).toBe(status);
  expect(res.headers()['content-type']).toContain('application/json');
  const body = JSON.parse(text);
  expect(Object.keys(body)).toEqual(['error']);
  expect(body.error.code).toBe(code);
  expect(typeof body.error.message).toBe('string');
  expect(body.error.message.length).toBeGreaterThan(3);
  return body.error;
}

test.describe('API', () => {
  test('info lists families, reasoners, solvers, data folders and limits', async ({ request }) => {
    const res = await request.get('/api/info');
    expect(res.status()).toBe(200);
    const info = await res.json();
    expect(info.reasoners).toEqual(expect.arrayContaining(['heuristic', 'openai', 'replay']));
    expect(info.solvers).toEqual(expect.arrayContaining(['auto', 'fast', 'ceres', 'ipopt']));
    expect(info.perceptions).toEqual(expect.arrayContaining(['labels', 'geometric']));
    expect(info.families.length).toBeGreaterThan(0);
    for (const f of info.families) {
      expect(typeof f.family).toBe('string');
      expect(f.levels.every((l) => l >= 1 && l <= 4)).toBe(true);
    }
    expect(info.data.length).toBeGreaterThan(0);
    expect(info.limits.max_body_bytes).toBe(4 * 1024 * 1024);
  });

  test('malformed JSON is 400 invalid_argument', async ({ request }) => {
    const res = await request.post('/api/table/task', {
      headers: { 'Content-Type': 'application/json' }, data: '{"level": 2, "seed": ',
    });
    await expectError(res, 400, 'invalid_argument');
  });

  test('a missing or mistyped field is 400 invalid_argument naming the field', async ({ request }) => {
    const e1 = await expectError(await request.post('/api/table/task', { data: { level: 9, seed: 1 } }), 400, 'invalid_argument');
    expect(e1.message).toContain('level');
    const e2 = await expectError(await request.post('/api/table/task', { data: { level: 'two', seed: 1 } }), 400, 'invalid_argument');
    expect(e2.message).toContain('level');
  });

  test('a body over --max-body (5 MiB against 4 MiB) is 413 payload_too_large', async ({ request }) => {
    const big = JSON.stringify({ level: 2, seed: 1, pad: 'x'.repeat(5 * 1024 * 1024) });
    const res = await request.post('/api/table/task', { headers: { 'Content-Type': 'application/json' }, data: big });
    await expectError(res, 413, 'payload_too_large');
  });

  test('an unknown task family is 404 not_found', async ({ request }) => {
    const e = await expectError(await request.post('/api/table/task', { data: { level: 2, family: 'no_such_family', seed: 1 } }),
                                404, 'not_found');
    expect(e.message).toContain('no_such_family');
  });

  test('a path outside the --data folders is 403 permission_denied', async ({ request }) => {
    const info = await (await request.get('/api/info')).json();
    await expectError(await request.post('/api/table/task', { data: { path: '/etc/passwd' } }), 403, 'permission_denied');
    await expectError(await request.post('/api/house/list', { data: { path: '/etc/passwd' } }), 403, 'permission_denied');
    // Climbing out of a data folder is outside too.
    const sneaky = `${info.data[0]}/../../../../../../etc/passwd`;
    await expectError(await request.post('/api/table/task', { data: { path: sneaky } }), 403, 'permission_denied');
    // A replay file outside: refused before any job starts.
    const task = (await post(request, '/api/table/task', { level: 1, seed: 1 })).task;
    await expectError(await request.post('/api/table/run', { data: { task, reasoner: { kind: 'replay', path: '/etc/passwd' } } }),
                      403, 'permission_denied');
  });

  test('a missing file inside the data folders is 404 not_found', async ({ request }) => {
    const info = await (await request.get('/api/info')).json();
    await expectError(await request.post('/api/table/task', { data: { path: `${info.data[0]}/no-such-task.json` } }),
                      404, 'not_found');
  });

  test('unknown routes and jobs are 404 not_found', async ({ request }) => {
    await expectError(await request.get('/api/no/such/route'), 404, 'not_found');
    await expectError(await request.get('/api/jobs/jnosuchjob'), 404, 'not_found');
    await expectError(await request.get('/api/jobs/jnosuchjob/events'), 404, 'not_found');
    await expectError(await request.post('/api/jobs/jnosuchjob/cancel', { data: {} }), 404, 'not_found');
    await expectError(await request.post('/api/jobs/jnosuchjob/control', { data: { action: 'step' } }), 404, 'not_found');
  });

  test('a control for a finished job is 409 failed_precondition', async ({ request }) => {
    const task = (await post(request, '/api/table/task', { level: 1, seed: 2 })).task;
    const run = await post(request, '/api/table/run', { task, reasoner: { kind: 'heuristic' } });
    expect(run.events).toBe(`/api/jobs/${run.job}/events`);
    const events = await jobEvents(request, run.job);
    expect(events[events.length - 1].event).toBe('done');
    await expectError(await request.post(`/api/jobs/${run.job}/control`, { data: { action: 'goto', point: [0.5, 0.5] } }),
                      409, 'failed_precondition');
  });

  test('jobs run at once, each with its own task and log', async ({ request }) => {
    const picks = [{ level: 1, seed: 1 }, { level: 2, seed: 4 }, { level: 3, seed: 2 }];
    const tasks = (await Promise.all(picks.map((p) => post(request, '/api/table/task', p)))).map((r) => r.task);
    const runs = await Promise.all(tasks.map((task) => post(request, '/api/table/run', { task, reasoner: { kind: 'heuristic' } })));
    expect(new Set(runs.map((r) => r.job)).size).toBe(picks.length);
    const logs = await Promise.all(runs.map((r) => jobEvents(request, r.job)));
    for (let i = 0; i < picks.length; i++) {
      const events = logs[i];
      expect(events[0].event).toBe('start');
      expect(events[0].data.task_id).toBe(tasks[i].id);
      const done = events[events.length - 1];
      expect(done.event).toBe('done');
      expect(done.data.episode.task_id).toBe(tasks[i].id);
      expect(done.data.episode.log.length).toBe(events.filter((e) => e.event === 'step').length);
      const st = await (await request.get(`/api/jobs/${runs[i].job}`)).json();
      expect(st).toEqual({ job: runs[i].job, kind: 'table', state: 'done', events: events.length });
    }
  });

  test('the page shows the API error message', async ({ page, request }) => {
    const errors = watchPageErrors(page);
    await page.goto('/#table');
    await page.getByTestId('table-source-generate').click();
    await page.getByTestId('table-level').selectOption('2');
    await page.getByTestId('table-family').waitFor();
    // An unknown family cannot be picked in the page; a task JSON without a scene graph can be pasted.
    await page.getByTestId('table-source-json').click();
    const bad = { id: 'broken', level: 1, instruction: 'Put the cup on the plate.', scene: { objects: 'none' }, goal: {} };
    await page.getByTestId('table-task-json').fill(JSON.stringify(bad));
    await page.getByTestId('table-use-json').click();
    const answer = await request.post('/api/table/observe', { data: { task: bad, perception: 'labels' } });
    expect(answer.status()).toBe(400);
    const { error } = await answer.json();
    await expect(page.getByTestId('table-error')).toBeVisible();
    await expect(page.getByTestId('table-error-text')).toContainText(error.message);
    await expect(page.getByTestId('table-error-text')).toContainText('invalid_argument');
    expect(errors).toEqual([]);
  });
});
