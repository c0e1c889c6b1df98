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

// The canvases matching each selector, as { title, n }: n counts their coloured pixels. The
// background, grids, axes and labels are grey (r = g = b), so a canvas with only its frame drawn
// counts none; title is its uPlot chart's, or the selector.
export async function colouredPixels(page, selectors) {
  return page.evaluate((sels) => {
    const count = (c) => {
      const t = document.createElement('canvas');
      t.width = c.width;
      t.height = c.height;
      const ctx = t.getContext('2d');
      ctx.fillStyle = '#fff';
      ctx.fillRect(0, 0, t.width, t.height);
      ctx.drawImage(c, 0, 0);
      const d = ctx.getImageData(0, 0, t.width, t.height).data;
      let n = 0;
      for (let i = 0; i < d.length; i += 4)
        if (Math.max(d[i], d[i + 1], d[i + 2]) - Math.min(d[i], d[i + 1], d[i + 2]) > 60) n++;
      return n;
    };
    const of = (sel) => [...document.querySelectorAll(sel)].map((c) => ({
      title: c.closest('.uplot')?.querySelector('.u-title')?.textContent || sel, n: count(c) }));
    return Object.fromEntries(sels.map((s) => [s, of(s)]));
  }, selectors);
}

// A test's checks: check(ok, what) prints each as it goes; finish() exits with 1 if any failed.
export function checks() {
  const failures = [];
  return {
    check: (ok, what) => {
      console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
      if (!ok) failures.push(what);
    },
    finish: () => {
      if (!failures.length) return;
      console.error(`${failures.length} check(s) failed`);
      process.exit(1);
    },
  };
}
