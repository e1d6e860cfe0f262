// Headless Debian Chromium driven by playwright-core for the console tests
// (`npx playwright install` cannot download browsers here, so we launch the
// system's /usr/bin/chromium with a fresh profile).
"use strict";
const fs = require("fs");
const os = require("os");
const path = require("path");
const { chromium } = require("playwright-core");

const CHROMIUM = process.env.USAR_CHROMIUM || "/usr/bin/chromium";
const ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
  "--disable-component-update", "--disable-sync", "--no-first-run"];

/**
 * Launches Chromium with a fresh --user-data-dir and opens one page.
 * Collects console errors and page errors in `errors` (tests assert there are none).
 */
async function launch({ width = 1400, height = 860 } = {}) {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), "usar-chromium-"));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM, headless: true, args: ARGS, viewport: { width, height }, acceptDownloads: true,
  });
  const page = context.pages()[0] || (await context.newPage());
  const errors = [];
  page.on("pageerror", (e) => errors.push(`page error: ${e.message}`));
  page.on("console", (m) => {
    if (m.type() === "error") errors.push(`console error: ${m.text()}`);
  });
  const close = async () => {
    try {
      await context.close();
    } catch {}
    fs.rmSync(profile, { recursive: true, force: true });
  };
  return { context, page, errors, close };
}

/** Directory for this run's screenshots: build/tests/screenshots. */
function screenshotDir() {
  const d = path.join(process.env.USAR_BUILD_DIR || os.tmpdir(), "tests", "screenshots");
  fs.mkdirSync(d, { recursive: true });
  return d;
}

/** Polls fn() in the page until it returns a truthy value; returns that value. */
async function waitInPage(page, what, fn, arg, timeoutMs) {
  try {
    const h = await page.waitForFunction(fn, arg, { timeout: timeoutMs, polling: 100 });
    return await h.jsonValue();
  } catch (e) {
    throw new Error(`timed out after ${timeoutMs} ms waiting for ${what} in the console`);
  }
}

module.exports = { launch, screenshotDir, waitInPage };
