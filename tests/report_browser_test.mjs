// The report in a real browser: simulates a short scenario with both controllers (rmpc compare),
// writes the report (rmpc report), opens it from file:// in headless Chromium and checks that
// every chart, every side and top view and the 3D replay drew data in colour, that nothing was logged
// as an error, and that moving the slider moves the arm on screen. Screenshots go to the work
// folder. Fails (never skips) without Chromium or the report's node_modules.
//   node report_browser_test.mjs RMPC SCENARIO WORK_DIR REPORT_DIR
import { execFileSync } from 'node:child_process';
import { mkdirSync, existsSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';

const [rmpc, scenario, work, reportDir] = process.argv.slice(2);
if (!existsSync(join(reportDir, 'node_modules', 'playwright-core')))
  throw new Error(`${reportDir}/node_modules/playwright-core missing: run bash tools/install-deps.sh`);
const { openReport, colouredPixels, checks } = await import(pathToFileURL(join(reportDir, 'browser.mjs')).href);
const { check, finish } = checks();

mkdirSync(work, { recursive: true });
const run = (...args) => execFileSync(rmpc, args, { stdio: ['ignore', 'pipe', 'inherit'] }).toString();
run('compare', '--scenario', scenario, '--csv-dir', work);
const html = join(work, 'report.html');
console.log(run('report', '--scenario', scenario, '--run', join(work, 'rmpc.csv'), '--run', join(work, 'ssm.csv'), '--out', html).trim());

const { page, errors, close } = await openReport(html);
try {
  // Coloured pixels per canvas: the runs' series, links and objects.
  const px = await colouredPixels(page, ['.uplot canvas', 'canvas.fig3-side', 'canvas.fig3-top', '#replay-canvas']);
  const drawn = { charts: px['.uplot canvas'], side: px['canvas.fig3-side'], top: px['canvas.fig3-top'],
    replay: px['#replay-canvas'][0], chartCount: await page.evaluate(() => window.rmpcReport.charts()) };
  // A frame alone has none; the thinnest series here has a few hundred.
  const kColoured = 100;
  // 2 Fig. 4, clearance, modes, 4 joints, 4 rates, solve times.
  check(drawn.charts.length === 13 && drawn.chartCount === 13, `13 charts (found ${drawn.charts.length})`);
  for (const c of drawn.charts) check(c.n >= kColoured, `chart "${c.title}" drew ${c.n} coloured pixels`);
  check(drawn.side.length >= 2 && drawn.side.length === drawn.top.length, `side and top views at each closest approach (${drawn.side.length})`);
  for (const c of [...drawn.side, ...drawn.top]) check(c.n >= kColoured, `${c.title} drew ${c.n} coloured pixels`);
  check(drawn.replay && drawn.replay.n >= kColoured, `3D replay drew ${drawn.replay?.n} coloured pixels`);
  const rows = await page.locator('#summary tr').count();
  check(rows >= 18, `summary table with ${rows} rows`);

  // The slider, moved with the mouse, moves the arm on screen.
  const replay = page.locator('#replay-canvas');
  await replay.scrollIntoViewIfNeeded();
  const before = await page.evaluate(() => window.rmpcReport.replay.endEffectorOnScreen());
  const shotBefore = await replay.screenshot({ path: join(work, 'replay-t0.png') });
  const slider = page.locator('#replay-slider');
  const box = await slider.boundingBox();
  await page.mouse.click(box.x + box.width * 0.45, box.y + box.height / 2);
  const label = await page.locator('#replay-time').textContent();
  const after = await page.evaluate(() => window.rmpcReport.replay.endEffectorOnScreen());
  const shotAfter = await replay.screenshot({ path: join(work, 'replay-slider.png') });
  const moved = Math.hypot(after.x - before.x, after.y - before.y);
  check(moved > 5, `slider to "${label}": the end effector moved ${moved.toFixed(1)} px on screen`);
  check(!shotBefore.equals(shotAfter), 'the replay canvas changed');

  // Play advances the time; pause stops it.
  await page.locator('#replay-play').click();
  await page.waitForTimeout(600);
  await page.locator('#replay-play').click();
  const played = await page.locator('#replay-time').textContent();
  check(played !== label, `play advanced the replay (${label} -> ${played})`);

  // Orbiting the camera (a drag on the canvas) changes the view.
  const rb = await replay.boundingBox();
  await page.mouse.move(rb.x + rb.width / 2, rb.y + rb.height / 2);
  await page.mouse.down();
  await page.mouse.move(rb.x + rb.width / 2 + 120, rb.y + rb.height / 2 + 30, { steps: 5 });
  await page.mouse.up();
  const orbit = await page.evaluate(() => window.rmpcReport.replay.endEffectorOnScreen());
  const shotOrbit = await replay.screenshot({ path: join(work, 'replay-orbit.png') });
  check(!shotOrbit.equals(shotAfter) && Math.hypot(orbit.x - after.x, orbit.y - after.y) > 2, 'dragging orbits the camera');

  await page.screenshot({ path: join(work, 'report-page.png'), fullPage: true });
  check(errors.length === 0, `no console errors${errors.length ? ': ' + errors.join('; ') : ''}`);
} finally {
  await close();
}
finish();
console.log(`screenshots in ${work}`);
