// The report in a real browser: simulates a short scenario with both controllers (rmpc compare),
// writes the report (rmpc report), opens it from file:// in headless Chromium and checks that
// every chart, every side and top view and the 3D replay drew data in colour, that nothing was logged
// as an error, and that moving the slider moves the arm on screen; then the report of a run with
// faults injected (the scenario with [guard] and [faults] tables added): its events drawn as markers
// on the time axis with their cause on hover, and listed in the events table. Screenshots go to the
// work folder. Fails (never skips) without Chromium or the report's node_modules.
//   node report_browser_test.mjs RMPC SCENARIO WORK_DIR REPORT_DIR
import { execFileSync } from 'node:child_process';
import { mkdirSync, existsSync, readFileSync, writeFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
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
  // 2 Fig. 4, clearance, modes, 4 joints, 4 rates, solve times; and the events of each run that has any.
  const data = await page.evaluate(() => JSON.parse(document.getElementById('rmpc-data').textContent));
  const charts = 13 + data.runs.filter((r) => r.events.t.length > 0).length;
  check(drawn.charts.length === charts && drawn.chartCount === charts, `${charts} charts (found ${drawn.charts.length})`);
  // An events chart may hold a marker or two (some tens of pixels each).
  for (const c of drawn.charts)
    check(c.n >= (c.title.includes('fault events') ? 40 : kColoured), `chart "${c.title}" drew ${c.n} coloured pixels`);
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

// A run with faults: all objects dropped out for 1.5 s at 5 s (beyond the guard's 1 s: a
// protective stop, object lost) and NaN positions at random, refused by the guard; and the
// safety monitor's interventions.
const text = readFileSync(scenario, 'utf8').replace(/^arm = "([^"]+)"/m,
  (m, arm) => `arm = "${resolve(dirname(scenario), arm)}"`);
const faulty = join(work, 'faulty.toml');
writeFileSync(faulty, text + '\n[faults.dropout]\nrate = 0.0\nsamples = 15\nobject = -1\ntimes = [5.0]\n' +
  '\n[faults.invalid]\nrate = 0.05\n' +
  '\n[guard]\nmax_speed = 2.0\nmax_age = 0.5\npredict_limit = 1.0\nposition_tolerance = 0.1\n' +
  // A cautious safety monitor (a lag of 0.3 s assumed), so that it slows and stops the arm.
  '\n[monitor]\nobject_speed = 2.0\nlag = 0.3\nmargin = 0.2\nposition_tolerance = 0.1\n');
const faultyCsv = join(work, 'faulty-ssm.csv');
run('simulate', '--scenario', faulty, '--controller', 'ssm', '--csv', faultyCsv);
const faultyHtml = join(work, 'faulty.html');
console.log(run('report', '--scenario', faulty, '--run', faultyCsv, '--out', faultyHtml).trim());
const second = await openReport(faultyHtml);
try {
  const { page } = second;
  const data = await page.evaluate(() => JSON.parse(document.getElementById('rmpc-data').textContent));
  const ev = data.runs[0].events;
  check(data.runs[0].events_file.endsWith('faulty-ssm.events.csv'), `the events read from ${data.runs[0].events_file}`);
  for (const kind of ['dropout', 'invalid', 'rejected', 'predicted', 'stop', 'intervention'])
    check(ev.kind.includes(kind), `the run has ${kind} events`);
  const events = (await colouredPixels(page, ['.uplot canvas']))['.uplot canvas'].filter((c) => c.title.includes('fault events'));
  check(events.length === 1 && events[0].n >= 100, `the events chart drew its markers (${events[0]?.n} coloured pixels)`);
  const rows = await page.locator('#events tbody tr').count();
  check(rows === Math.min(ev.t.length, 5000), `the events table lists the run's events (${rows} of ${ev.t.length})`);
  const tableText = await page.locator('#events').textContent();
  check(tableText.includes('object lost') && tableText.includes('non-finite') &&
    (tableText.includes('slowed') || tableText.includes('stopped')), 'the table shows the causes');
  // Hovering at the stop's time shows it with its cause.
  const stop = ev.t[ev.kind.findIndex((k, i) => k === 'stop' && ev.cause[i] === 'object lost')];
  const tMax = Math.max(...data.runs.map((r) => r.t[r.t.length - 1] + data.arm.dt));
  const over = page.locator('#fault-events .u-over').first();
  await over.scrollIntoViewIfNeeded();
  const box = await over.boundingBox();
  await page.mouse.move(box.x + box.width * (stop / tMax), box.y + box.height / 2);
  const hover = await page.locator('#events-hover-0').textContent();
  check(hover.includes('stop: object lost'), `hovering at ${stop.toFixed(2)} s shows "${hover}"`);
  await page.locator('#fault-events').screenshot({ path: join(work, 'report-events.png') });
  check(second.errors.length === 0, `no console errors in the faulty run's report${second.errors.length ? ': ' + second.errors.join('; ') : ''}`);
} finally {
  await second.close();
}
finish();
console.log(`screenshots in ${work}`);
