// The report in a real browser: Debian's chromium, headless, driven by puppeteer-core, opens
// report.html from disk (no network) and must show no console error, no failed load, a drawn 3D
// view (pixels of the canvas that are not the background, in the pieces' colours), sliders
// that change the drawing, and every picture loaded.
// Usage: node report_test.js DIR/report.html SCREENSHOT.png
'use strict';
const path = require('path');
const puppeteer = require('puppeteer-core');

function fail(message) {
  console.error('FAIL: ' + message);
  process.exitCode = 1;
}

(async () => {
  const html = path.resolve(process.argv[2]);
  const shot = process.argv[3] ? path.resolve(process.argv[3]) : null;
  const browser = await puppeteer.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    headless: true,
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
  try {
    const page = await browser.newPage();
    const problems = [];
    page.on('console', m => { if (m.type() === 'error') problems.push('console error: ' + m.text()); });
    page.on('pageerror', e => problems.push('page error: ' + e.message));
    page.on('requestfailed', r => problems.push('failed to load ' + r.url()));
    page.on('request', r => { if (!r.url().startsWith('file://') && !r.url().startsWith('data:')) problems.push('network request: ' + r.url()); });
    await page.setViewport({width: 1200, height: 900});
    await page.goto('file://' + html, {waitUntil: 'load', timeout: 120000});
    await page.waitForFunction('window.zomefabReady !== undefined', {timeout: 120000});
    const ready = await page.evaluate('window.zomefabReady');
    if (ready !== true) fail('the 3D view did not start: ' + ready + ' (' + await page.$eval('#no3d', e => e.textContent) + ')');
    const stats = await page.evaluate('window.zomefabStats');
    // Pixels of the canvas: share that is not the background, and of those, share in colour
    // (pieces: saturated; the model ghost and the balls are grey).
    const measure = () => page.evaluate(() => {
      const c = document.getElementById('scene');
      const img = new Image();
      return new Promise(resolve => {
        img.onload = () => {
          const t = document.createElement('canvas');
          t.width = img.width; t.height = img.height;
          const g = t.getContext('2d');
          g.drawImage(img, 0, 0);
          const d = g.getImageData(0, 0, t.width, t.height).data;
          let drawn = 0, coloured = 0;
          for (let i = 0; i < d.length; i += 4) {
            const r = d[i], gg = d[i + 1], b = d[i + 2];
            if (Math.abs(r - 238) + Math.abs(gg - 238) + Math.abs(b - 238) > 12) drawn++;
            if (Math.max(r, gg, b) - Math.min(r, gg, b) > 40) coloured++;
          }
          resolve({drawn: drawn / (d.length / 4), coloured: coloured / (d.length / 4), url: c.toDataURL().length});
        };
        img.src = c.toDataURL('image/png');
      });
    });
    const full = await measure();
    if (!(full.drawn > 0.05)) fail('the 3D view is blank: ' + (100 * full.drawn).toFixed(2) + ' % of its pixels drawn');
    if (!(full.coloured > 0.02)) fail('no pieces in colour in the 3D view: ' + (100 * full.coloured).toFixed(2) + ' %');
    if (shot) await (await page.$('#view')).screenshot({path: shot});
    // The assembly slider at 0: the frame alone, no coloured pieces... but struts are coloured too:
    // the coloured share must drop.
    await page.$eval('#step', e => { e.value = 0; e.dispatchEvent(new Event('input')); });
    const frameOnly = await measure();
    if (!(frameOnly.coloured < full.coloured * 0.8)) fail('step 0 still shows the pieces (' + frameOnly.coloured + ' vs ' + full.coloured + ')');
    const text = await page.$eval('#step-text', e => e.textContent);
    if (!/frame alone/.test(text)) fail('step 0 text: ' + text);
    await page.$eval('#step', e => { e.value = e.max; e.dispatchEvent(new Event('input')); });
    await page.$eval('#explode', e => { e.value = 100; e.dispatchEvent(new Event('input')); });
    const exploded = await measure();
    if (Math.abs(exploded.drawn - full.drawn) < 1e-4 && Math.abs(exploded.coloured - full.coloured) < 1e-4) fail('the exploded view is the same drawing');
    // Every picture on the page loaded.
    const broken = await page.$$eval('img', imgs => imgs.filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.getAttribute('src')));
    if (broken.length) fail('pictures that did not load: ' + broken.join(', '));
    for (const p of problems) fail(p);
    console.log(JSON.stringify({ready, stats, full, frameOnly, exploded, pictures: await page.$$eval('img', i => i.length)}));
  } finally {
    await browser.close();
  }
})().catch(e => { fail(e.stack || String(e)); });
