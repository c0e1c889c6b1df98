// The campaign report in a real browser: runs a small campaign (rmpc campaign on the CI spec),
// writes its report (rmpc report --campaign), opens it from file:// in headless Chromium and
// checks that every distribution chart drew data in colour, that the statistics and runs tables
// hold every family and run with its replay commands, that the table of contacts, stops and
// fallbacks by cause has a row per family and controller, that filtering and sorting the runs
// work, and that nothing was logged as an error. A screenshot goes to the work folder. Fails (never
// skips) without Chromium or the report's node_modules.
//   node campaign_browser_test.mjs RMPC SPEC WORK_DIR REPORT_DIR
import { execFileSync } from 'node:child_process';
import { mkdirSync, existsSync, rmSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';

const [rmpc, spec, work, reportDir] = process.argv.slice(2);
if (!existsSync(join(reportDir, 'node_modules', 'playwright-core')))
  throw new Error(`${reportDir}/node_modules/playwright-core missing: run bash tools/install-deps.sh`);
const { openReport, colouredPixels, checks } = await import(pathToFileURL(join(reportDir, 'browser.mjs')).href);
const { check, finish } = checks();

mkdirSync(work, { recursive: true });
const results = join(work, 'campaign.sqlite');
rmSync(results, { force: true });
const run = (...args) => execFileSync(rmpc, args, { stdio: ['ignore', 'pipe', 'inherit'] }).toString();
run('campaign', '--spec', spec, '--out', results, '--workers', '2');
const html = join(work, 'campaign.html');
console.log(run('report', '--campaign', results, '--out', html).trim());

const { page, errors, close } = await openReport(html);
try {
  const data = await page.evaluate(() => JSON.parse(document.getElementById('rmpc-data').textContent));
  // Coloured pixels per chart, as the run report's test counts them.
  const drawn = { charts: (await colouredPixels(page, ['.uplot canvas']))['.uplot canvas'],
    chartCount: await page.evaluate(() => window.rmpcReport.charts()) };
  // rmpc: the ratio; both: least clearance; rmpc: iterations p99 and max.
  check(drawn.charts.length === 5 && drawn.chartCount === 5, `5 distribution charts (found ${drawn.charts.length})`);
  // A chart of a few points in several colours still has some hundreds.
  for (const c of drawn.charts) check(c.n >= 100, `chart "${c.title}" drew ${c.n} coloured pixels`);
  const titles = drawn.charts.map((c) => c.title).join(' | ');
  for (const want of ['rmpc: completion time / the baseline', 'rmpc: least whole-arm clearance', 'ssm: least whole-arm clearance', 'iterations, p99', 'iterations, max'])
    check(titles.includes(want), `a chart "${want}"`);
  check(!(await page.content()).includes('WebGLRenderer'), 'three.js is not inlined');

  const statRows = await page.locator('#statistics tr').count();
  // The reference runs (no objects) first, then each family.
  check(statRows === 1 + (data.families.length + 1) * data.controllers.length, `statistics: a row per family and controller (${statRows - 1})`);
  const statText = await page.locator('#statistics').textContent();
  for (const f of data.families) check(statText.includes(f), `statistics show family ${f}`);

  // The contacts, stops and fallbacks by cause: the same rows, each cause a column.
  const causeRows = await page.locator('#causes tr').count();
  check(causeRows === statRows, `causes: a row per family and controller (${causeRows - 1})`);
  const causeHeads = (await page.locator('#causes th').allTextContents()).join(' | ');
  for (const want of ['unavoidable', 'monitor interventions', 'object lost', 'over iterations', 'injected'])
    check(causeHeads.includes(want), `causes show "${want}"`);

  const rows = page.locator('#runs tbody tr');
  const expected = (data.families.length * data.seeds + 1) * data.controllers.length;
  check((await rows.count()) === data.runs.length && data.runs.length === expected, `runs table: every run (${await rows.count()} of ${data.runs.length}, ${expected} expected)`);
  const first = data.runs.find((r) => r.family !== data.reference_family);
  const runsText = await page.locator('#runs').textContent();
  check(runsText.includes(`rmpc simulate --spec ${data.spec_file} --family ${first.family} --seed ${first.seed} --controller ${first.controller}`),
    'the first run shows its simulate command with the spec file');
  check(runsText.includes(`rmpc report --spec ${data.spec_file} --family ${first.family} --seed ${first.seed} --run`), 'and its report command');

  const reference = data.runs.find((r) => r.family === data.reference_family);
  check(reference && runsText.includes(`--family '${data.reference_family}' --seed ${reference.seed}`), 'a reference run shows its replay, its family quoted');
  const lostColumns = await page.locator('#statistics th').evaluateAll((ths) => ths.filter((t) => t.textContent.startsWith('lost')).length);
  check(lostColumns === 3, `statistics show the time lost (median, p90, worst): ${lostColumns} columns`);

  // Filtering by family, then by text; sorting by a heading, both ways.
  const family = data.families[1];
  await page.selectOption('#runs-family', family);
  const perFamily = data.runs.filter((r) => r.family === family).length;
  check((await rows.count()) === perFamily, `family filter keeps ${family}'s ${perFamily} runs (${await rows.count()})`);
  await page.selectOption('#runs-family', '');
  await page.fill('#runs-filter', 'ssm');
  check((await rows.count()) === data.runs.length / 2, `text filter "ssm" keeps half the runs (${await rows.count()})`);
  await page.fill('#runs-filter', '');
  const clearanceColumn = await page.locator('#runs thead th').evaluateAll((ths) => ths.findIndex((t) => t.textContent.startsWith('least clearance')));
  const heading = page.locator('#runs thead th').nth(clearanceColumn);
  const column = async () => (await page.locator(`#runs tbody tr td:nth-child(${clearanceColumn + 1})`).allTextContents()).map(Number).filter((v) => !Number.isNaN(v));
  await heading.click();
  const up = await column();
  check(up.every((v, i) => i === 0 || up[i - 1] <= v), 'a click on least clearance sorts the runs up');
  await heading.click();
  const down = await column();
  check(down.every((v, i) => i === 0 || down[i - 1] >= v) && down[0] === up[up.length - 1], 'a second click sorts them down');

  await page.screenshot({ path: join(work, 'campaign-page.png'), fullPage: true });
  check(errors.length === 0, `no console errors${errors.length ? ': ' + errors.join('; ') : ''}`);
} finally {
  await close();
}
finish();
console.log(`screenshot in ${work}`);
