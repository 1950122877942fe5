// SPDX-License-Identifier: GPL-3.0-or-later
// Loads a `topomorph report` in Debian's headless chromium (playwright-core, no downloaded
// browser) and checks what a reader would see: no console errors or page errors, no request
// leaving the report folder, every image decoded (naturalWidth > 0), at least MIN_IMAGES of them,
// and a full-page screenshot that is not blank (pixel variance).
//   node report_test.js REPORT_DIR MIN_IMAGES SCREENSHOT_PNG
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const { pathToFileURL } = require('url');
const { chromium } = require('playwright-core');

const [reportDir, minImagesText, screenshotPath] = process.argv.slice(2);
const minImages = Number(minImagesText);
const failures = [];
const fail = (message) => failures.push(message);

async function main() {
  const index = path.join(reportDir, 'index.html');
  if (!fs.existsSync(index)) throw new Error(`${index} does not exist`);
  const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'topomorph-chromium-'));
  const context = await chromium.launchPersistentContext(userDataDir, {
    executablePath: '/usr/bin/chromium',
    headless: true,
    viewport: { width: 1400, height: 1000 },
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
      '--disable-component-update', '--disable-sync'],
  });
  try {
    const page = await context.newPage();
    page.on('console', (m) => { if (m.type() === 'error') fail(`console error: ${m.text()}`); });
    page.on('pageerror', (e) => fail(`page error: ${e.message}`));
    page.on('requestfailed', (r) => fail(`request failed: ${r.url()} (${r.failure() && r.failure().errorText})`));
    page.on('request', (r) => { if (!r.url().startsWith('file:')) fail(`request outside the report folder: ${r.url()}`); });
    const url = pathToFileURL(index).href;
    const response = await page.goto(url, { waitUntil: 'load' });
    if (response && !response.ok()) fail(`loading ${url}: status ${response.status()}`);

    // Every image has loaded and decoded; the page names nothing outside its folder.
    const images = await page.evaluate(async () => {
      const all = Array.from(document.images);
      await Promise.all(all.map((img) => (img.complete ? null : new Promise((r) => { img.onload = r; img.onerror = r; }))));
      return all.map((img) => ({ src: img.getAttribute('src'), complete: img.complete, width: img.naturalWidth }));
    });
    if (images.length < minImages) fail(`${images.length} images on the page, expected at least ${minImages}`);
    for (const img of images) if (!img.complete || img.width <= 0) fail(`broken image: ${img.src}`);
    const outside = await page.evaluate(() => Array.from(document.querySelectorAll('[src], [href]'))
      .map((e) => e.getAttribute('src') || e.getAttribute('href'))
      .filter((u) => /^[a-z][a-z0-9+.-]*:/i.test(u) || u.startsWith('//')));
    for (const u of outside) fail(`reference outside the report folder: ${u}`);
    const sections = await page.evaluate(() => Array.from(document.querySelectorAll('section h2')).map((h) => h.textContent));
    for (const wanted of ['Run summary', 'Distance heatmap', 'Nearest neighbours', 'Correspondences', 'Blends', 'Exploration map'])
      if (!sections.includes(wanted)) fail(`no section "${wanted}" (sections: ${sections.join(', ')})`);

    // A screenshot that is not blank: the variance of its grey levels, measured by the browser.
    const shot = await page.screenshot({ fullPage: true, path: screenshotPath });
    const stats = await page.evaluate(async (b64) => {
      const img = new Image();
      img.src = `data:image/png;base64,${b64}`;
      await img.decode();
      const canvas = document.createElement('canvas');
      canvas.width = img.naturalWidth;
      canvas.height = img.naturalHeight;
      const ctx = canvas.getContext('2d');
      ctx.drawImage(img, 0, 0);
      const d = ctx.getImageData(0, 0, canvas.width, canvas.height).data;
      let sum = 0, sum2 = 0;
      const n = d.length / 4;
      for (let k = 0; k < d.length; k += 4) {
        const grey = 0.299 * d[k] + 0.587 * d[k + 1] + 0.114 * d[k + 2];
        sum += grey;
        sum2 += grey * grey;
      }
      const mean = sum / n;
      return { width: canvas.width, height: canvas.height, mean, variance: sum2 / n - mean * mean };
    }, shot.toString('base64'));
    if (!(stats.variance > 100)) fail(`the screenshot looks blank: grey variance ${stats.variance.toFixed(1)} (mean ${stats.mean.toFixed(1)})`);
    console.log(`report_test: ${images.length} images, ${sections.length} sections, screenshot ${stats.width} x ${stats.height} px, ` +
      `grey variance ${stats.variance.toFixed(1)}`);
  } finally {
    await context.close();
    fs.rmSync(userDataDir, { recursive: true, force: true });
  }
}

main().then(() => {
  if (failures.length > 0) {
    for (const f of failures) console.error(`FAIL: ${f}`);
    process.exit(1);
  }
  console.log('report_test: ok');
}, (e) => {
  console.error(`FAIL: ${e.stack || e}`);
  process.exit(1);
});
