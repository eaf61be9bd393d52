// The Solvers view: generate an example placement problem, refine it, switch the solver; the page
// lists what /api/solvers/refine answers for the same problem.
const { test, expect } = require('@playwright/test');
const { post, screenshotPath, watchPageErrors } = require('./helpers');

const EXAMPLE = { seed: 3, objects: 8 };

async function expectSolution(page, want) {
  await expect(page.getByTestId('solvers-feasible')).toHaveText(want.feasible ? 'feasible' : 'infeasible');
  const poses = (want.solution && want.solution.poses) || [];
  await expect(page.getByTestId('solvers-pose-row')).toHaveCount(poses.length);
  for (let k = 0; k < poses.length; k++) {
    const cells = page.getByTestId('solvers-pose-row').nth(k).locator('td');
    await expect(cells.nth(0)).toHaveText(poses[k].id);
    await expect(cells.nth(1)).toHaveText(poses[k].x.toFixed(4));
    await expect(cells.nth(2)).toHaveText(poses[k].y.toFixed(4));
  }
  const nBefore = want.before.violations.length;
  const nAfter = want.after.violations.length;
  await expect(page.getByTestId('solvers-before').getByTestId('solvers-violation')).toHaveCount(nBefore);
  await expect(page.getByTestId('solvers-after').getByTestId('solvers-violation')).toHaveCount(nAfter);
  if (want.summary && want.summary.solver_used)
    await expect(page.getByTestId('solvers-solver-used')).toHaveText(`solver: ${want.summary.solver_used}`);
}

test.describe('Solvers', () => {
  test('generate an example, refine it, switch the solver', async ({ page, request }, testInfo) => {
    const errors = watchPageErrors(page);
    const { problem } = await post(request, '/api/solvers/example', EXAMPLE);
    expect(problem.objects.length).toBe(EXAMPLE.objects);
    const wantAuto = await post(request, '/api/solvers/refine', { problem, solver: 'auto', seed: 1 });
    expect(wantAuto.feasible).toBe(true);
    expect(wantAuto.after.violations).toEqual([]);

    await page.goto('/#solvers');
    await page.getByTestId('solvers-example-seed').fill(String(EXAMPLE.seed));
    await page.getByTestId('solvers-example-objects').fill(String(EXAMPLE.objects));
    await page.getByTestId('solvers-example').click();
    await expect(page.getByTestId('solvers-problem')).not.toHaveValue('');
    expect(JSON.parse(await page.getByTestId('solvers-problem').inputValue())).toEqual(problem);
    for (const o of problem.objects) await expect(page.getByTestId(`solvers-object-${o.id}`)).toHaveCount(1);
    await expect(page.getByTestId('solvers-region')).toHaveCount(1);

    await page.getByTestId('solvers-solver').selectOption('auto');
    await page.getByTestId('solvers-refine').click();
    await expectSolution(page, wantAuto);
    await expect(page.getByTestId('solvers-after').getByTestId('solvers-no-violation')).toHaveText('none');
    // Refined poses are drawn for the movable objects.
    const movable = problem.objects.filter((o) => o.movable !== false).length;
    await expect(page.getByTestId('solvers-svg').locator('.refined')).toHaveCount(movable);
    await page.evaluate(() => window.scrollTo(0, 0));
    await page.screenshot({ path: screenshotPath(testInfo, 'studio-solvers.png'), fullPage: true });

    // Switching the solver refines again.
    const wantCeres = await post(request, '/api/solvers/refine', { problem, solver: 'ceres', seed: 1 });
    await page.getByTestId('solvers-solver').selectOption('ceres');
    await expectSolution(page, wantCeres);
    expect(errors).toEqual([]);
  });

  test('a pasted problem that is not JSON is refused in the page, an invalid one by the API', async ({ page, request }) => {
    const errors = watchPageErrors(page);
    await page.goto('/#solvers');
    await page.getByTestId('solvers-problem').fill('{"region": [[0, 0], ');
    await page.getByTestId('solvers-refine').click();
    await expect(page.getByTestId('solvers-error-text')).toContainText('not JSON');
    const bad = { region: [[0, 0], [1, 0], [1, 1]], objects: [{ id: 'a', shape: 'hexagon', size_m: [0.1, 0.1], current_pose: { x: 0.5, y: 0.5 } }] };
    const answer = await request.post('/api/solvers/refine', { data: { problem: bad, solver: 'auto' } });
    expect(answer.status()).toBe(400);
    const { error } = await answer.json();
    await page.getByTestId('solvers-problem').fill(JSON.stringify(bad));
    await page.getByTestId('solvers-refine').click();
    await expect(page.getByTestId('solvers-error-text')).toContainText(error.message);
    expect(errors).toEqual([]);
  });
});
