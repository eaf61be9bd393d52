// The House view: one object-goal episode in step mode (step, step, a clicked subgoal, play, pause,
// play to the end), checked against the job's own events; and a cancelled episode.
const { test, expect } = require('@playwright/test');
const { jobEvents, screenshotPath, watchPageErrors } = require('./helpers');

const HOUSE_FILE = 'tiny-val.jsonl.gz';
const HOUSE_INDEX = 1; // tiny-val #1: 5 rooms; its first episode (seed 1) takes the heuristic about 8 reasoning steps
const EPISODES = { count: 4, seed: 1 };
const CLICK = [0.5, 0.62]; // where the user sends the agent, in the view's normalized coordinates

/** Opens the House view and picks the house file, the house, and the first episode drawn. */
async function pickEpisode(page) {
  await page.goto('/#house');
  const file = page.getByTestId('house-file');
  await expect(file.locator('option', { hasText: HOUSE_FILE })).toHaveCount(1);
  const value = await file.locator('option', { hasText: HOUSE_FILE }).getAttribute('value');
  await file.selectOption(value);
  await expect(page.getByTestId('house-index').locator(`option[value="${HOUSE_INDEX}"]`)).toHaveCount(1);
  await page.getByTestId('house-index').selectOption(String(HOUSE_INDEX));
  await expect(page.getByTestId('house-map-img')).toHaveAttribute('src', /^data:image\/png;base64,/);
  await page.getByTestId('house-ep-count').fill(String(EPISODES.count));
  await page.getByTestId('house-ep-seed').fill(String(EPISODES.seed));
  await page.getByTestId('house-ep-load').click();
  await expect(page.getByTestId('house-episode').locator('option[value="0"]')).toHaveCount(1);
  await page.getByTestId('house-episode').selectOption('0');
  return value;
}

async function jobOf(page) {
  await expect(page.getByTestId('house-job')).toHaveText(/^job \S+/);
  return (await page.getByTestId('house-job').textContent()).replace(/^job /, '');
}

test.describe('House', () => {
  test('step, click a subgoal, play to the end: the page shows the episode the events tell', async ({ page, request }, testInfo) => {
    const errors = watchPageErrors(page);
    const path = await pickEpisode(page);
    const episodes = (await (await request.post('/api/house/episodes', {
      data: { path, index: HOUSE_INDEX, count: EPISODES.count, seed: EPISODES.seed } })).json()).episodes;
    await page.getByTestId('house-mode').selectOption('step');
    await page.getByTestId('house-start').click();
    const job = await jobOf(page);
    const state = page.getByTestId('house-state');
    const rows = page.getByTestId('house-step-row');

    // The episode waits for a control before its first reasoning step.
    await expect(state).toHaveText('waiting');
    await expect(page.getByTestId('house-title')).toContainText(episodes[0].target_type);
    await expect(page.getByTestId('house-view-img')).toHaveAttribute('src', /^data:image\/png;base64,/);
    await expect(page.getByTestId('house-agent')).toHaveCount(1);
    await expect(page.getByTestId('house-pause')).toBeDisabled();

    // Two steps by the reasoner.
    for (let k = 1; k <= 2; k++) {
      await page.getByTestId('house-step').click();
      await expect(rows).toHaveCount(k);
      await expect(state).toHaveText(/^(waiting|done)$/);
    }
    expect(await state.textContent()).toBe('waiting');
    await expect(page.getByTestId('house-thought')).not.toHaveText('');

    // The user gives the third subgoal by clicking the view.
    const img = page.getByTestId('house-view-img');
    const box = await img.boundingBox();
    await page.mouse.click(box.x + CLICK[0] * box.width, box.y + CLICK[1] * box.height);
    await expect(rows).toHaveCount(3);

    // Play, pause, step once more, play to the end.
    await expect(state).toHaveText(/^(waiting|done)$/);
    if ((await state.textContent()) === 'waiting') {
      await page.getByTestId('house-play').click();
      await page.getByTestId('house-pause').click().catch(() => {}); // the episode may end first
      await expect(state).toHaveText(/^(waiting|done)$/, { timeout: 60_000 });
      if ((await state.textContent()) === 'waiting') {
        const before = await rows.count();
        await page.getByTestId('house-step').click();
        await expect(rows).toHaveCount(before + 1);
        await expect(state).toHaveText(/^(waiting|done)$/);
        if ((await state.textContent()) === 'waiting') await page.getByTestId('house-play').click();
      }
    }
    await expect(state).toHaveText('done', { timeout: 90_000 });

    // The job's own record.
    const events = await jobEvents(request, job);
    expect(events[0].event).toBe('start');
    const steps = events.filter((e) => e.event === 'step').map((e) => e.data);
    const done = events[events.length - 1];
    expect(done.event).toBe('done');
    // In step mode every view before a reasoning step waited for a control (the page's controls).
    expect(events.filter((e) => e.event === 'view').length).toBeGreaterThanOrEqual(4);
    await expect(rows).toHaveCount(steps.length);
    // The clicked subgoal is the third step's proposed point.
    expect(steps[2].proposed[0]).toBeCloseTo(CLICK[0], 1);
    expect(steps[2].proposed[1]).toBeCloseTo(CLICK[1], 1);
    // The last step, the first step, and the outcome as the events say.
    const last = steps[steps.length - 1];
    await expect(page.getByTestId('house-thought')).toHaveText(last.thought || '(no rationale)');
    await expect(page.getByTestId('house-outcome')).toHaveText(String(last.outcome));
    await expect(page.getByTestId('house-success')).toHaveText(done.data.success ? 'success' : 'not found');
    await expect(page.getByTestId('house-done-steps')).toHaveText(String(done.data.steps));
    await expect(page.getByTestId('house-spl')).toHaveText(Number(done.data.spl).toFixed(3));
    await rows.nth(0).click();
    await expect(page.getByTestId('house-thought')).toHaveText(steps[0].thought || '(no rationale)');
    await expect(page.getByTestId('house-action')).toHaveText(steps[0].parsed_action);
    await rows.nth(0).click(); // back to following the latest step
    if (last.trajectory && last.trajectory.length > 1) await expect(page.getByTestId('house-trajectory')).toHaveCount(1);

    // The picture: the last step the reasoner planned a path for (its subgoal, path and rationale).
    let k = steps.length - 1;
    while (k > 0 && !(steps[k].path_F && steps[k].path_F.length > 1 && steps[k].thought && steps[k].image)) k--;
    await rows.nth(k).click();
    await expect(page.getByTestId('house-thought')).toHaveText(steps[k].thought || '(no rationale)');
    if (steps[k].subgoal_F) await expect(page.getByTestId('house-subgoal')).toHaveCount(1);
    if (steps[k].path_F && steps[k].path_F.length > 1) await expect(page.getByTestId('house-path')).toHaveCount(1);
    await page.evaluate(() => window.scrollTo(0, 0));
    await page.screenshot({ path: screenshotPath(testInfo, 'studio-house.png'), fullPage: true });
    expect(errors).toEqual([]);
  });

  test('an episode waiting for a control can be cancelled', async ({ page, request }) => {
    const errors = watchPageErrors(page);
    await pickEpisode(page);
    await page.getByTestId('house-mode').selectOption('step');
    await page.getByTestId('house-start').click();
    const job = await jobOf(page);
    await expect(page.getByTestId('house-state')).toHaveText('waiting');
    await page.getByTestId('house-cancel').click();
    await expect(page.getByTestId('house-state')).toHaveText('cancelled');
    await expect(page.getByTestId('house-done-status')).toHaveText('the episode was cancelled');
    const st = await (await request.get(`/api/jobs/${job}`)).json();
    expect(st.kind).toBe('house');
    expect(st.state).toBe('cancelled');
    const events = await jobEvents(request, job);
    expect(events[events.length - 1].event).toBe('cancelled');
    expect(events.filter((e) => e.event === 'step')).toHaveLength(0);
    const res = await request.post(`/api/jobs/${job}/control`, { data: { action: 'step' } });
    expect(res.status()).toBe(409);
    expect((await res.json()).error.code).toBe('failed_precondition');
    expect(errors).toEqual([]);
  });
});
