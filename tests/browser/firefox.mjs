// The web app in Firefox: serves dist/ on 127.0.0.1, drives Firefox ESR with puppeteer-core (24, for node 18 and later) over
// WebDriver BiDi through the page's `window.tracksim` hook, the mouse and the keyboard, and prints
// one closing line "browser: N passed, N failed (Firefox)". Firefox gives WebGL2 only with a
// display: run it under Xvfb (`xvfb-run -a node tests/browser/firefox.mjs dist`); its last check
// starts one with WebGL turned off, for the page's message. A screenshot goes to
// target/browser-artifacts/.
import { mkdir } from 'node:fs/promises';
import { join, resolve } from 'node:path';
import puppeteer from 'puppeteer-core';
import { serve, checks, assert, state, frames, pngBusyness, linkRestoresEnd, segmentedLogSplits } from './harness.mjs';

const root = resolve(process.argv[2] || 'dist');
const artefacts = resolve('target/browser-artifacts');
await mkdir(artefacts, { recursive: true });
const server = await serve(root);
const { check, finish } = checks();
const browser = await puppeteer.launch({
  browser: 'firefox', executablePath: process.env.FIREFOX || '/usr/bin/firefox-esr',
  headless: false, protocolTimeout: 180000,
});
console.log(`firefox: ${await browser.version()}`);

// puppeteer-core 24 sends a screen orientation with every viewport
// (emulation.setScreenOrientationOverride), a command some Firefox ESR 140 releases do not know;
// the viewport itself is set by the command beside it, so only that refusal is let pass
async function setViewport(page, viewport) {
  try {
    await page.setViewport(viewport);
  } catch (e) {
    if (!/setScreenOrientationOverride/.test(String(e))) throw e;
  }
}

const consoleErrors = [];
async function openApp(url) {
  const page = await browser.newPage();
  await setViewport(page, { width: 1280, height: 800 });
  page.on('console', m => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  page.on('pageerror', e => consoleErrors.push(String(e)));
  await page.goto(url);
  await page.waitForFunction(() => window.tracksim && JSON.parse(window.tracksim.state()).end, { timeout: 120000, polling: 200 });
  return page;
}

let page;
await check('page loads, hook appears, no console errors', async () => {
  page = await openApp(server.base);
  await frames(page, 30);
  assert(consoleErrors.length === 0, 'console errors: ' + consoleErrors.join(' | '));
  const presets = await page.evaluate(() => window.tracksim.presets());
  assert(presets.includes('paper-a-right-turn') && presets.includes('warthog'), 'presets: ' + presets);
});

await check('canvas is not blank (screenshot saved)', async () => {
  const png = Buffer.from(await page.screenshot({ path: join(artefacts, 'firefox.png') }));
  const busy = pngBusyness(png);
  assert(busy > 0.01, `screenshot looks blank (busyness ${busy})`);
});

await check('setParam changes the end point; a bad value is refused naming its key', async () => {
  const a = (await state(page)).end;
  assert(await page.evaluate(() => window.tracksim.setParam('mu_y', 0.3)) === true, 'setParam');
  const b = (await state(page)).end;
  assert(Math.hypot(a.x - b.x, a.y - b.y) > 0.01, `end did not move: ${JSON.stringify([a, b])}`);
  const bad = await page.evaluate(() => window.tracksim.setParam('m', -1));
  assert(typeof bad === 'string' && bad.includes('`m`'), 'bad value answered ' + bad);
});

await check('a click on a slider moves its value', async () => {
  await page.evaluate(() => window.tracksim.loadPreset('paper-a-right-turn'));
  await frames(page, 5);
  const st = await state(page);
  const rect = st.ui_rects['control:mu_y'];
  assert(rect, 'no rect for the mu_y slider');
  const before = st.params.mu_y;
  // the rect spans the rail (egui's 100 px), the value and the label: press 80 px along the rail;
  // egui sees the pointer frame by frame: hover first, then press and release on later frames
  const [x, y] = [rect[0] + Math.min(80, rect[2] / 4), rect[1] + rect[3] / 2];
  await page.mouse.move(x, y);
  await frames(page, 5);
  await page.mouse.down();
  await frames(page, 3);
  await page.mouse.up();
  await frames(page, 5);
  const after = (await state(page)).params.mu_y;
  assert(after > before + 0.05, `mu_y ${before} -> ${after}`);
});

await check('a CSV dropped on the canvas is overlaid with its error figures', async () => {
  const before = (await state(page)).errors.length;
  await page.evaluate(() => {
    const d = new DataTransfer();
    d.items.add(new File(['t;x;y\n0;0;0\n1;0.5;-0.1\n2;0.9;-0.5\n'], 'dropped.csv', { type: 'text/csv' }));
    const canvas = document.getElementById('the_canvas_id');
    for (const type of ['dragover', 'drop']) canvas.dispatchEvent(new DragEvent(type, { dataTransfer: d, bubbles: true, cancelable: true }));
  });
  await page.waitForFunction(n => JSON.parse(window.tracksim.state()).errors.length === n + 1, { timeout: 15000, polling: 100 }, before);
  const e = (await state(page)).errors.at(-1);
  assert(e.name === 'dropped.csv' && e.trajectory && e.trajectory.rms_m > 0, 'figures: ' + JSON.stringify(e));
});

await check('a segmented log opens split by its window column, each segment with its figures and its start chosen, its columns chosen again', () => segmentedLogSplits(page));

await check('a shared link restores the same end point', () => linkRestoresEnd(page, openApp));

await check('driving live with the arrow keys moves the vehicle', async () => {
  assert(await page.evaluate(() => window.tracksim.drive()) === true, 'drive');
  // the keys go to the focused page and canvas: the shared link's page was in front
  await page.bringToFront();
  await page.evaluate(() => document.querySelector('canvas').focus());
  await frames(page, 5);
  await page.keyboard.down('ArrowUp');
  await frames(page, 90);
  // read while the key is held: once it is up, the next frame drives by nothing
  const d = (await state(page)).drive;
  await page.keyboard.up('ArrowUp');
  assert(d && d.running && d.source === 'keyboard' && d.bytes[0] > 128, 'not driving by the keys: ' + JSON.stringify(d));
  assert(Math.hypot(d.pose[0], d.pose[1]) > 0.05, 'the vehicle did not move: ' + JSON.stringify(d));
});


await browser.close();

await check('with WebGL turned off the page says why in one line, without a panic', async () => {
  const bare = await puppeteer.launch({
    browser: 'firefox', executablePath: process.env.FIREFOX || '/usr/bin/firefox-esr', headless: true,
    extraPrefsFirefox: { 'webgl.disabled': true },
  });
  try {
    const p = await bare.newPage();
    const errors = [];
    p.on('pageerror', e => errors.push(String(e)));
    await p.goto(server.base);
    await p.waitForFunction(() => /could not start/.test(document.getElementById('loading_text')?.textContent || ''), { timeout: 60000, polling: 200 });
    const text = await p.evaluate(() => document.getElementById('loading_text').textContent);
    assert(text.includes('no WebGL2 canvas') && text.includes('another browser') && !text.includes('\n'), 'message: ' + text);
    assert(errors.length === 0, 'page errors: ' + errors.join(' | '));
  } finally { await bare.close(); }
});

server.close();
process.exit(finish('Firefox'));
