// Opens a report in Debian's Chromium (/usr/bin/chromium, headless) through playwright-core, as
// the browser test (tests/report_browser_test.mjs) and the README's figures
// (tools/report-figures.mjs) do. The flags keep Chromium off the network (this machine's is
// closed) and give it WebGL without a GPU (SwiftShader).
import { existsSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';

export const chromiumPath = process.env.RMPC_CHROMIUM || '/usr/bin/chromium';

// Returns { page, errors, close }; `errors` collects console errors and page errors.
export async function openReport(htmlPath, viewport = { width: 1280, height: 900 }) {
  if (!existsSync(chromiumPath))
    throw new Error(`${chromiumPath} not found: install Debian's chromium (bash tools/install-deps.sh)`);
  if (!existsSync(htmlPath)) throw new Error(`${htmlPath}: no such report`);
  const profile = mkdtempSync(join(tmpdir(), 'rmpc-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: chromiumPath,
    headless: true,
    viewport,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync',
      '--enable-unsafe-swiftshader', '--use-angle=swiftshader'],
  });
  const page = context.pages()[0] || (await context.newPage());
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(`console: ${m.text()}`); });
  page.on('pageerror', (e) => errors.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => errors.push(`request failed: ${r.url().slice(0, 120)}`));
  await page.goto(pathToFileURL(resolve(htmlPath)).href);
  await page.waitForFunction(() => window.rmpcReport && window.rmpcReport.ready, null, { timeout: 20000 })
    .catch((e) => { throw new Error(`the report did not finish drawing: ${e.message}; ${errors.join('; ')}`); });
  const close = async () => { await context.close(); rmSync(profile, { recursive: true, force: true }); };
  return { page, errors, close };
}
