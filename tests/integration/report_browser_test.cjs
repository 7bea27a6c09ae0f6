// Opens surfscout report.html files from disk in Debian's headless Chromium
// (playwright-core, found through NODE_PATH) and checks what a reader sees:
// no console error, page error or failed request; every plot loaded; the 3D
// viewer ready with a canvas that is not just the clear colour; with several
// views, the selector draws each. Saves a screenshot of the viewer per view,
// SCREENSHOT_PREFIX_view<N>.png.
// Usage: node report_browser_test.cjs PROFILE_DIR REPORT_HTML SCREENSHOT_PREFIX [REPORT_HTML SCREENSHOT_PREFIX ...]
const { chromium } = require('playwright-core');
const { pathToFileURL } = require('node:url');

const [profileDir, ...pages] = process.argv.slice(2);
// The viewer's clear colour (viewer.js kClearColor) and how far a pixel must
// be from it to count as drawn.
const kClear = [0xf3, 0xf4, 0xf6];
const kTolerance = 12;
const kMinDrawnShare = 0.01;
const kTimeoutMs = 60000;

async function drawnShare(page) {
  return page.evaluate(
    ([clear, tolerance]) => {
      const canvas = document.querySelector('#viewer canvas');
      const copy = document.createElement('canvas');
      copy.width = canvas.width;
      copy.height = canvas.height;
      const context = copy.getContext('2d');
      context.drawImage(canvas, 0, 0);
      const pixels = context.getImageData(0, 0, copy.width, copy.height).data;
      let drawn = 0;
      for (let i = 0; i < pixels.length; i += 4) {
        const far = [0, 1, 2].some((c) => Math.abs(pixels[i + c] - clear[c]) > tolerance);
        if (far) ++drawn;
      }
      return drawn / (pixels.length / 4);
    },
    [kClear, kTolerance],
  );
}

/// The problems found on one page.
async function checkPage(context, htmlFile, shotPrefix) {
  const problems = [];
  const page = await context.newPage();
  page.on('console', (message) => {
    if (message.type() === 'error') problems.push(`console error: ${message.text()}`);
  });
  page.on('pageerror', (error) => problems.push(`page error: ${error.message}`));
  page.on('requestfailed', (request) =>
    problems.push(`failed request: ${request.url()} (${request.failure().errorText})`),
  );
  try {
    await page.goto(pathToFileURL(htmlFile).href);
    await page.waitForFunction(() => document.documentElement.dataset.viewerReady, null, {
      timeout: kTimeoutMs,
    });
    const ready = await page.evaluate(() => document.documentElement.dataset.viewerReady);
    if (ready !== '1') throw new Error(`the viewer failed (data-viewer-ready="${ready}")`);
    const brokenImages = await page.evaluate(() =>
      [...document.images].filter((img) => !img.complete || img.naturalWidth === 0).map((img) => img.src),
    );
    if (brokenImages.length) problems.push(`plots not loaded: ${brokenImages.join(', ')}`);
    const views = await page.locator('select.viewer-view option').count();
    for (let view = 0; view < Math.max(1, views); ++view) {
      if (view > 0) {
        await page.selectOption('select.viewer-view', String(view));
        await page.waitForFunction(
          (index) => document.documentElement.dataset.viewerView === index,
          String(view),
          { timeout: kTimeoutMs },
        );
      }
      const share = await drawnShare(page);
      const shot = `${shotPrefix}_view${view}.png`;
      await page.locator('#viewer').screenshot({ path: shot });
      console.log(`view ${view}: ${(100 * share).toFixed(1)} % of the canvas drawn; screenshot ${shot}`);
      if (!(share >= kMinDrawnShare)) {
        problems.push(`view ${view}: only ${(100 * share).toFixed(2)} % of the canvas differs from the clear colour`);
      }
    }
  } catch (error) {
    problems.push(`${error.message}`);
  } finally {
    await page.close();
  }
  return problems.map((problem) => `${htmlFile}: ${problem}`);
}

async function main() {
  if (!profileDir || pages.length === 0 || pages.length % 2 !== 0) {
    console.log('FAIL: usage: node report_browser_test.cjs PROFILE_DIR REPORT_HTML SCREENSHOT_PREFIX ...');
    process.exit(2);
  }
  const context = await chromium.launchPersistentContext(profileDir, {
    executablePath: '/usr/bin/chromium',
    headless: true,
    viewport: { width: 1400, height: 1000 },
    // Without the networking switches Chromium keeps calling home, which this
    // offline machine refuses. Headless, WebGL runs on SwiftShader (no GPU).
    args: [
      '--no-sandbox',
      '--disable-gpu',
      '--disable-quic',
      '--no-first-run',
      '--disable-background-networking',
      '--disable-component-update',
      '--disable-sync',
    ],
  });
  const problems = [];
  try {
    for (let i = 0; i + 1 < pages.length; i += 2) {
      problems.push(...(await checkPage(context, pages[i], pages[i + 1])));
    }
  } finally {
    await context.close();
  }
  if (problems.length) {
    for (const problem of problems) console.log(`FAIL: ${problem}`);
    process.exit(1);
  }
  console.log(`${pages.length / 2} report(s): viewers ready, no errors`);
}

main().catch((error) => {
  console.log(`FAIL: ${error.stack || error}`);
  process.exit(1);
});
