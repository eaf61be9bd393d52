// The Table view against the API's own answer: the same task with the heuristic reasoner is
// deterministic, so the page must show the same rationale, moves and goal check as a script gets.
const { test, expect } = require('@playwright/test');
const { post, jobEvents, screenshotPath, downloadJson, watchPageErrors } = require('./helpers');

const TASK = { level: 3, seed: 3 };

/** Runs TASK with the heuristic through the API alone: {task, observation, start, steps, done}. */
async function apiEpisode(request) {
  const { task } = await post(request, '/api/table/task', TASK);
  const observation = await post(request, '/api/table/observe', { task, perception: 'labels' });
  const run = await post(request, '/api/table/run', {
    task, reasoner: { kind: 'heuristic' }, noise: 0, rationale: true, refine: true, perception: 'labels',
  });
  const events = await jobEvents(request, run.job);
  const names = events.map((e) => e.event);
  expect(names[0]).toBe('start');
  expect(names[names.length - 1]).toBe('done');
  expect(names.slice(1, -1).every((n) => n === 'step')).toBe(true);
  return {
    task, observation, start: events[0].data, steps: events.filter((e) => e.event === 'step').map((e) => e.data),
    done: events[events.length - 1].data,
  };
}

/** The rationale behind record k: its own, or that of the earlier record of the same answer. */
function thoughtOf(steps, k) {
  for (let j = k; j >= 0 && steps[j].step === steps[k].step; j--) if (steps[j].thought) return steps[j].thought;
  return '';
}

test.describe('Table', () => {
  test('pick a task, run the heuristic, step through the moves, check the goal', async ({ page, request }, testInfo) => {
    const errors = watchPageErrors(page);
    const want = await apiEpisode(request);
    expect(want.steps.length).toBeGreaterThan(2);
    expect(want.done.moves).toBeGreaterThan(1);

    await page.goto('/#table');
    await page.getByTestId('table-level').selectOption(String(TASK.level));
    await page.getByTestId('table-family').selectOption('');
    await page.getByTestId('table-seed').fill(String(TASK.seed));
    await page.getByTestId('table-generate').click();

    // The task, its instruction and the perceived scene graph.
    await expect(page.getByTestId('table-task-id')).toHaveText(want.task.id);
    await expect(page.getByTestId('table-instruction')).toHaveValue(want.task.instruction);
    await expect(page.getByTestId('table-object-row')).toHaveCount(want.observation.objects.length);
    await expect(page.getByTestId('table-relation')).toHaveCount(want.observation.relations.length);
    for (const o of want.observation.objects) await expect(page.getByTestId(`overlay-object-${o.id}`)).toHaveCount(1);
    await expect(page.getByTestId('table-image')).toHaveAttribute('src', want.observation.image);
    for (const o of want.task.scene.objects) await expect(page.getByTestId(`topview-object-${o.id}`)).toHaveCount(1);

    // Run and wait for the goal check.
    await page.getByTestId('table-run').click();
    await expect(page.getByTestId('table-state')).toHaveText('done');
    await expect(page.getByTestId('table-success')).toHaveText(want.done.success ? 'success' : 'not reached');
    await expect(page.getByTestId('table-said-done')).toHaveText(want.done.said_done ? 'said done' : 'did not say done');
    await expect(page.getByTestId('table-moves')).toHaveText(String(want.done.moves));
    await expect(page.getByTestId('table-steps')).toHaveText(String(want.done.steps));
    await expect(page.getByTestId('table-message')).toHaveText(want.done.message);
    expect((await page.getByTestId('table-goal-text').textContent()).trim()).toBe(want.done.goal.trim());
    await expect(page.getByTestId('table-step-row')).toHaveCount(want.steps.length);
    const failedRows = want.steps.filter((st) => !/^(ok|done)/.test(st.result)).length;
    await expect(page.locator('[data-testid="table-step-row"].bad')).toHaveCount(failedRows);
    const collisions = want.steps.filter((st) => st.collision).length;
    await expect(page.locator('[data-testid="table-step-row"].collision')).toHaveCount(collisions);

    // Step through the records from the start, then back.
    const n = want.steps.length;
    await page.getByTestId('table-first').click();
    await expect(page.getByTestId('table-step-pos')).toHaveText(`start · ${n} step record(s)`);
    await expect(page.getByTestId('table-back')).toBeDisabled();
    for (let k = 0; k < n; k++) {
      await page.getByTestId('table-step').click();
      const st = want.steps[k];
      await expect(page.getByTestId('table-step-pos')).toHaveText(`step record ${k + 1} of ${n}`);
      // The rationale: the record's own, or (a record continuing a refined plan) its answer's.
      await expect(page.getByTestId('table-thought')).toHaveText(thoughtOf(want.steps, k) || '(no rationale)');
      await expect(page.getByTestId('table-action')).toHaveText(st.parsed_action);
      await expect(page.getByTestId('table-result')).toHaveText(st.result);
      // The record's image (a record without one, like "done", shows the latest before it).
      const shown = [...want.steps.slice(0, k + 1)].reverse().find((r) => r.image);
      await expect(page.getByTestId('table-image')).toHaveAttribute('src', shown ? shown.image : want.observation.image);
      await expect(page.getByTestId('table-step-collision')).toHaveCount(st.collision ? 1 : 0);
      // The top view: the world after the record, and the target layout of the answer it executes.
      for (const o of st.scene.objects) await expect(page.getByTestId(`topview-object-${o.id}`)).toHaveCount(1);
      let j = k;
      while (j > 0 && !(want.steps[j].plan && want.steps[j].plan.length) && want.steps[j - 1].step === st.step) j--;
      const plan = want.steps[j].step === st.step ? want.steps[j].plan || [] : [];
      await expect(page.getByTestId('table-topview').locator('.plan-outline')).toHaveCount(
        plan.filter((m) => m.outline_to && m.outline_to.length).length);
    }
    await expect(page.getByTestId('table-step')).toBeDisabled();
    await page.getByTestId('table-back').click();
    await page.getByTestId('table-back').click();
    await expect(page.getByTestId('table-step-pos')).toHaveText(`step record ${n - 2} of ${n}`);
    await expect(page.getByTestId('table-thought')).toHaveText(thoughtOf(want.steps, n - 3) || '(no rationale)');
    // A step with a move: the proposed and executed points are listed.
    const k = want.steps.findIndex((st) => st.executed);
    expect(k).toBeGreaterThanOrEqual(0);
    await page.getByTestId('table-step-row').nth(k).click();
    const p = want.steps[k].proposed;
    await expect(page.getByTestId('table-proposed')).toHaveText(
      `(${p.start[0].toFixed(2)}, ${p.start[1].toFixed(2)}) → (${p.end[0].toFixed(2)}, ${p.end[1].toFixed(2)})`);

    // The episode log export is the done event's episode.
    const [dl] = await Promise.all([page.waitForEvent('download'), page.getByTestId('table-export-episode').click()]);
    const episode = await downloadJson(dl);
    expect(episode).toEqual(want.done.episode);

    await page.evaluate(() => window.scrollTo(0, 0));
    await page.screenshot({ path: screenshotPath(testInfo, 'studio-table.png'), fullPage: true });
    expect(errors).toEqual([]);
  });

  test('drag an object on the top view, export the edited task, run again', async ({ page, request }) => {
    const errors = watchPageErrors(page);
    const { task } = await post(request, '/api/table/task', { level: 1, seed: 5 });
    await page.goto('/#table');
    await page.getByTestId('table-level').selectOption('1');
    await page.getByTestId('table-family').selectOption('');
    await page.getByTestId('table-seed').fill('5');
    await page.getByTestId('table-generate').click();
    await expect(page.getByTestId('table-task-id')).toHaveText(task.id);

    const obj = task.scene.objects.find((o) => !o.on);
    const shape = page.getByTestId(`topview-object-${obj.id}`);
    const box = await shape.boundingBox();
    const svgBox = await page.getByTestId('table-topview').boundingBox();
    // Metres per screen pixel from the drawn table polygon.
    const xs = task.scene.table.polygon.map((q) => q[0]);
    const tableBox = await page.getByTestId('table-topview').locator('.table-top').boundingBox();
    const mPerPx = (Math.max(...xs) - Math.min(...xs)) / tableBox.width;
    const cx = box.x + box.width / 2;
    const cy = box.y + box.height / 2;
    // Move it 0.10 m towards the table's centre along x (stays on the table).
    const dxM = obj.pose.x > 0 ? -0.1 : 0.1;
    expect(svgBox.width).toBeGreaterThan(100);
    await page.mouse.move(cx, cy);
    await page.mouse.down();
    await page.mouse.move(cx + dxM / mPerPx / 2, cy, { steps: 4 });
    await page.mouse.move(cx + dxM / mPerPx, cy, { steps: 4 });
    await page.mouse.up();
    await expect(page.getByTestId('table-edited')).toBeVisible();

    const [dl] = await Promise.all([page.waitForEvent('download'), page.getByTestId('table-export-task').click()]);
    const edited = await downloadJson(dl);
    const moved = edited.scene.objects.find((o) => o.id === obj.id);
    expect(moved.pose.x).toBeCloseTo(obj.pose.x + dxM, 1);
    expect(moved.pose.y).toBeCloseTo(obj.pose.y, 1);
    for (const o of edited.scene.objects.filter((o) => o.id !== obj.id && !o.on))
      expect(o.pose).toEqual(task.scene.objects.find((q) => q.id === o.id).pose);

    const [sceneDl] = await Promise.all([page.waitForEvent('download'), page.getByTestId('table-export-scene').click()]);
    expect(await downloadJson(sceneDl)).toEqual(edited.scene);

    // The edited scene runs: the page's run ends like the API's run of the exported task.
    await page.getByTestId('table-run').click();
    await expect(page.getByTestId('table-state')).toHaveText('done');
    const run = await post(request, '/api/table/run', { task: edited, reasoner: { kind: 'heuristic' } });
    const events = await jobEvents(request, run.job);
    const done = events[events.length - 1].data;
    await expect(page.getByTestId('table-moves')).toHaveText(String(done.moves));
    await expect(page.getByTestId('table-success')).toHaveText(done.success ? 'success' : 'not reached');
    expect(errors).toEqual([]);
  });
});
