// The README's figures, cut from a report by headless Chromium so that they are drawn once, by
// the report itself: Fig. 4 (end-effector height over time, both controllers) and Fig. 3 (the
// RMPC's side and top views at the closest approaches).
//   node tools/report-figures.mjs REPORT.html OUT_DIR
// writes OUT_DIR/report-fig3.png and OUT_DIR/report-fig4.png.
import { mkdirSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const [html, out] = process.argv.slice(2);
if (!html || !out) {
  console.error('usage: node tools/report-figures.mjs REPORT.html OUT_DIR');
  process.exit(2);
}
const reportDir = resolve(dirname(fileURLToPath(import.meta.url)), '..', 'report');
const { openReport } = await import(pathToFileURL(join(reportDir, 'browser.mjs')).href);
mkdirSync(out, { recursive: true });
const { page, errors, close } = await openReport(html);
try {
  for (const [selector, file] of [['#fig4', 'report-fig4.png'], ['#fig3-rmpc', 'report-fig3.png']]) {
    await page.locator(selector).screenshot({ path: join(out, file) });
    console.log(`${join(out, file)} (${selector})`);
  }
  if (errors.length) throw new Error(`the report logged errors: ${errors.join('; ')}`);
} finally {
  await close();
}
