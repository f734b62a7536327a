// Browser test of the tracksim web app: serves dist/ on 127.0.0.1, drives headless Chromium with
// playwright-core through the page's `window.tracksim` hook and real mouse clicks, and prints one
// closing line "browser: N passed, N failed (Chromium)". Artefacts (screenshot, timings) go to
// target/browser-artifacts/.
import { readFile, mkdir, writeFile, mkdtemp, rm } from 'node:fs/promises';
import { join, resolve } from 'node:path';
import { tmpdir } from 'node:os';
import { inflateSync } from 'node:zlib';
import { execFileSync } from 'node:child_process';
import { chromium } from 'playwright-core';
import { serve, checks, assert, state, frames, pngBusyness, linkRestoresEnd, segmentedLogSplits } from './harness.mjs';

const root = resolve(process.argv[2] || 'dist');
const artefacts = resolve('target/browser-artifacts');

const server = await serve(root);
const base = server.base;

const { check, finish } = checks();
// Speed targets are measured here, not asserted: each timed check prints its figure against its
// target (a `timing:` line; scripts/speed-report.py puts them in docs/speed.md) and fails only
// past GROSS times the target, which a slow or shared machine does not reach but a hang, a lost
// cache or a per-frame recomputation does.
const GROSS = 10;
function timed(value, target, unit, what) {
  console.log(`timing: ${what} ${value.toFixed(1)} ${unit} against a target of ${target} ${unit}: ${value <= target ? 'meets' : 'misses'} it`);
  assert(value < GROSS * target, `${what} ${value.toFixed(1)} ${unit}, over ${GROSS} times its target of ${target} ${unit}`);
}

// The RGBA pixels of an 8-bit RGB or RGBA PNG (a page screenshot): { width, height, at(x, y) }.
function pngPixels(png) {
  let off = 8; const idat = []; let width = 0, height = 0, type = 6;
  while (off < png.length) {
    const len = png.readUInt32BE(off); const kind = png.toString('ascii', off + 4, off + 8);
    if (kind === 'IHDR') { width = png.readUInt32BE(off + 8); height = png.readUInt32BE(off + 12); type = png[off + 17]; }
    if (kind === 'IDAT') idat.push(png.subarray(off + 8, off + 8 + len));
    off += 12 + len;
  }
  const raw = inflateSync(Buffer.concat(idat));
  const bpp = type === 6 ? 4 : 3, stride = width * bpp;
  const out = Buffer.alloc(height * stride);
  for (let y = 0; y < height; y++) {
    const f = raw[y * (stride + 1)];
    for (let i = 0; i < stride; i++) {
      const x = raw[y * (stride + 1) + 1 + i];
      const a = i >= bpp ? out[y * stride + i - bpp] : 0;
      const b = y > 0 ? out[(y - 1) * stride + i] : 0;
      const c = i >= bpp && y > 0 ? out[(y - 1) * stride + i - bpp] : 0;
      let v;
      if (f === 0) v = x; else if (f === 1) v = x + a; else if (f === 2) v = x + b;
      else if (f === 3) v = x + ((a + b) >> 1);
      else { const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c); v = x + (pa <= pb && pa <= pc ? a : pb <= pc ? b : c); }
      out[y * stride + i] = v & 255;
    }
  }
  return { width, height, at: (x, y) => [out[y * stride + x * bpp], out[y * stride + x * bpp + 1], out[y * stride + x * bpp + 2]] };
}

// WCAG contrast of two [r, g, b] colours.
function contrast(a, b) {
  const lum = c => { const l = c.map(v => { v /= 255; return v <= 0.04045 ? v / 12.92 : ((v + 0.055) / 1.055) ** 2.4; }); return 0.2126 * l[0] + 0.7152 * l[1] + 0.0722 * l[2]; };
  const [x, y] = [lum(a), lum(b)];
  return (Math.max(x, y) + 0.05) / (Math.min(x, y) + 0.05);
}

const flags = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync'];
const userDir = await mkdtemp(join(tmpdir(), 'tracksim-chromium-'));
const browser = await chromium.launchPersistentContext(userDir, {
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium', args: flags, headless: true,
  viewport: { width: 1280, height: 800 },
});
await mkdir(artefacts, { recursive: true });

// the middle value of `xs` (the upper one of an even count)
const median = xs => [...xs].sort((x, y) => x - y)[xs.length >> 1];

const consoleErrors = [];
const firstFrames = [];
// a new page at `url`, timed to its first frame with a run; `what` it is for names the timing
async function openApp(url, what) {
  const page = await browser.newPage();
  page.on('console', m => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  page.on('pageerror', e => consoleErrors.push(String(e)));
  const t0 = Date.now();
  await page.goto(url);
  await page.waitForFunction(() => window.tracksim && JSON.parse(window.tracksim.state()).end, null, { timeout: 120000 });
  firstFrames.push(Date.now() - t0);
  console.log(`timing: first frame with a run ${Date.now() - t0} ms after the page was asked for (${what})`);
  return page;
}

let page;
await check('page loads, hook appears, no console errors', async () => {
  page = await openApp(base, 'the checks');
  await page.waitForTimeout(1500);
  assert(consoleErrors.length === 0, 'console errors: ' + consoleErrors.join(' | '));
  const presets = await page.evaluate(() => window.tracksim.presets());
  assert(presets.includes('paper-a-right-turn'), 'presets: ' + presets);
});

await check('canvas is not blank (screenshot saved)', async () => {
  const png = await page.screenshot({ path: join(artefacts, 'app.png') });
  const busy = pngBusyness(png);
  assert(busy > 0.01, `screenshot looks blank (busyness ${busy})`);
});

await check('setParam changes the end point', async () => {
  const a = (await state(page)).end;
  const r = await page.evaluate(() => window.tracksim.setParam('mu_y', 0.3));
  assert(r === true, 'setParam returned ' + r);
  const b = (await state(page)).end;
  assert(Math.hypot(a.x - b.x, a.y - b.y) > 0.01, `end did not move: ${JSON.stringify([a, b])}`);
  const bad = await page.evaluate(() => window.tracksim.setParam('m', -1));
  assert(typeof bad === 'string' && bad.includes('`m`'), 'bad value answered ' + bad);
  assert((await state(page)).last_error.includes('`m`'), 'last_error names the key');
});

await check('a CSV given to the file chooser shows its error figures', async () => {
  const rect = (await state(page)).ui_rects.open_csv;
  assert(rect, 'no rect for the Open CSV button');
  const csv = 't,x,y\n0,0,0\n1,0.6,-0.05\n2,1.1,-0.4\n3,1.3,-1.0\n';
  // rfd opens the browser's file chooser at once when the click's user activation is still live,
  // otherwise it shows its own small dialog whose file input the user clicks: handle both.
  const chooserEvent = page.waitForEvent('filechooser', { timeout: 20000 });
  // egui sees the pointer frame by frame: hover first, then press and release on later frames
  const [cx, cy] = [rect[0] + rect[2] / 2, rect[1] + rect[3] / 2];
  await page.mouse.move(cx, cy);
  await page.waitForTimeout(300);
  await page.mouse.down();
  await page.waitForTimeout(100);
  await page.mouse.up();
  const first = await Promise.race([
    chooserEvent.then(c => ({ c })),
    page.waitForSelector('#rfd-input', { state: 'attached', timeout: 20000 }).then(() => ({ overlay: true })),
  ]);
  let chooser = first.c;
  if (!chooser) {
    await page.screenshot({ path: join(artefacts, 'rfd-dialog.png') });
    [chooser] = await Promise.all([page.waitForEvent('filechooser', { timeout: 15000 }), page.click('#rfd-input')]);
  }
  await chooser.setFiles({ name: 'measured.csv', mimeType: 'text/csv', buffer: Buffer.from(csv) });
  // rfd's dialog (if shown) closes on the file input's change event
  await page.waitForFunction(() => JSON.parse(window.tracksim.state()).errors.length === 1, null, { timeout: 15000 });
  const e = (await state(page)).errors[0];
  assert(e.name === 'measured.csv' && e.trajectory && e.trajectory.rms_m > 0 && e.trajectory.path_rms_percent > 0,
    'figures: ' + JSON.stringify(e));
  const bad = await page.evaluate(() => window.tracksim.loadCsv('t,x,y\n0,0,0\n1,oops,0\n', 'bad.csv'));
  assert(typeof bad === 'string' && bad.includes('line 3'), 'bad csv answered ' + bad);
  assert((await state(page)).errors.length === 1, 'the loaded overlay stays');
});

await check('a CSV dropped on the canvas is overlaid too, in UTF-16 as well, and a workbook or a file too large refused', async () => {
  const before = (await state(page)).errors.length;
  const csv = 't;x;y\n0;0;0\n1;0.5;-0.1\n2;0.9;-0.5\n';
  const dt = await page.evaluateHandle(text => {
    const d = new DataTransfer();
    d.items.add(new File([text], 'dropped.csv', { type: 'text/csv' }));
    return d;
  }, csv);
  await page.dispatchEvent('#the_canvas_id', 'dragover', { dataTransfer: dt });
  await page.dispatchEvent('#the_canvas_id', 'drop', { dataTransfer: dt });
  await page.waitForFunction(n => JSON.parse(window.tracksim.state()).errors.length === n + 1, before, { timeout: 15000 });
  const e = (await state(page)).errors.at(-1);
  assert(e.name === 'dropped.csv' && e.trajectory, 'figures: ' + JSON.stringify(e));
  // the same log as Excel's "Unicode Text" writes it (UTF-16 with its mark) reads alike; a
  // workbook is refused saying what it is
  const drop = async (bytes, name) => {
    const d = await page.evaluateHandle(([b, n]) => {
      const t = new DataTransfer();
      t.items.add(new File([new Uint8Array(b)], n));
      return t;
    }, [bytes, name]);
    await page.dispatchEvent('#the_canvas_id', 'dragover', { dataTransfer: d });
    await page.dispatchEvent('#the_canvas_id', 'drop', { dataTransfer: d });
  };
  const utf16 = [0xff, 0xfe, ...[...csv].flatMap(c => [c.charCodeAt(0), 0])];
  await drop(utf16, 'unicode.csv');
  await page.waitForFunction(n => JSON.parse(window.tracksim.state()).errors.length === n + 2, before, { timeout: 15000 });
  const u = (await state(page)).errors.at(-1);
  assert(u.name === 'unicode.csv' && u.trajectory.rms_m === e.trajectory.rms_m, 'UTF-16 figures: ' + JSON.stringify(u));
  await drop([0x50, 0x4b, 3, 4, 20, 0, 6, 0], 'log.xlsx');
  await page.waitForFunction(() => (JSON.parse(window.tracksim.state()).last_error || '').includes('zip archive'), null, { timeout: 15000 });
  assert((await state(page)).errors.length === before + 2, 'the workbook added nothing');
  // a file over the browser's limit (256 MiB) is refused by its size, before it is read
  const huge = await page.evaluateHandle(() => {
    const t = new DataTransfer();
    t.items.add(new File([new ArrayBuffer((256 << 20) + 1)], 'huge.csv'));
    return t;
  });
  await page.dispatchEvent('#the_canvas_id', 'dragover', { dataTransfer: huge });
  await page.dispatchEvent('#the_canvas_id', 'drop', { dataTransfer: huge });
  await page.waitForFunction(() => (JSON.parse(window.tracksim.state()).last_error || '').includes('more than the 256 MiB'), null, { timeout: 15000 });
  const said = (await state(page)).last_error;
  assert(said.includes('huge.csv') && !said.includes('\n'), 'the refusal: ' + said);
  assert((await state(page)).errors.length === before + 2, 'the huge file added nothing');
});

await check('a log of unknown column names waits for them and loads with chooseColumns', async () => {
  const before = (await state(page)).errors.length;
  const csv = 'zeit [ms];ost;nord;links [rpm];rechts [rpm]\n0;0;0;60;60\n500;0.2;0;60;60\n1000;0.4;0.01;60;66\n';
  const asked = await page.evaluate(t => window.tracksim.loadCsv(t, 'robot.csv'), csv);
  assert(typeof asked === 'string' && asked.includes('choose them'), 'loadCsv answered ' + asked);
  const p = (await state(page)).pending_columns;
  assert(p && p.name === 'robot.csv' && p.header.length === 5 && p.segment_by === null, 'pending: ' + JSON.stringify(p));
  const bad = await page.evaluate(() => window.tracksim.chooseColumns('t=zeit [ms]:furlong,x=ost,y=nord'));
  assert(typeof bad === 'string' && bad.includes('furlong'), 'a bad unit answered ' + bad);
  const ok = await page.evaluate(() => window.tracksim.chooseColumns('t=zeit [ms],x=ost,y=nord,w_l=links [rpm],w_r=rechts [rpm]'));
  assert(ok === true, 'chooseColumns answered ' + ok);
  const st = await state(page);
  assert(st.pending_columns === null && st.errors.length === before + 1, 'after: ' + JSON.stringify(st.errors));
  const e = st.errors.at(-1);
  assert(e.name === 'robot.csv' && e.trajectory && e.omega_percent, 'figures: ' + JSON.stringify(e));
  // its columns chosen again: read again in its place, nothing added
  const i = st.errors.length - 1;
  const again = await page.evaluate(k => window.tracksim.columnsAgain(k), i);
  assert(again === true, 'columnsAgain answered ' + again);
  const waiting = (await state(page)).pending_columns;
  assert(waiting && waiting.name === 'robot.csv' && waiting.replaces === i, 'pending again: ' + JSON.stringify(waiting));
  const swapped = await page.evaluate(() => window.tracksim.chooseColumns('t=zeit [ms],x=nord,y=ost'));
  assert(swapped === true, 'chooseColumns answered ' + swapped);
  const st2 = await state(page);
  const e2 = st2.errors.at(-1);
  assert(st2.pending_columns === null && st2.errors.length === before + 1 && e2.name === 'robot.csv', 'after again: ' + JSON.stringify(st2.errors));
  assert(e2.trajectory.rms_m !== e.trajectory.rms_m && !e2.omega_percent, 'read with x and y swapped, no speeds: ' + JSON.stringify(e2));
});

await check('loading a log keeps the controls panel as wide as it was', async () => {
  await page.evaluate(() => window.tracksim.loadPreset('paper-a-right-turn'));
  await page.waitForTimeout(300);
  const before = (await state(page)).ui_rects.controls;
  assert(before, 'no rect for the controls panel');
  const csv = 't,x,y\n0,0,0\n1,0.6,-0.05\n2,1.1,-0.4\n3,1.3,-1.0\n';
  const r = await page.evaluate(t => window.tracksim.loadCsv(t, 'a-log-with-a-rather-long-file-name-of-a-field-trial.csv'), csv);
  assert(r === true, 'load: ' + r);
  await page.waitForTimeout(300);
  const after = (await state(page)).ui_rects.controls;
  assert(Math.abs(after[2] - before[2]) < 1, `the controls panel went from ${before[2]} to ${after[2]} px wide`);
});

await check('a pinned run is drawn in a colour that reads on the light theme', async () => {
  await page.evaluate(() => window.tracksim.loadPreset('paper-a-right-turn'));
  assert(await page.evaluate(() => window.tracksim.setTheme('light')) === true, 'setTheme');
  assert(await page.evaluate(() => window.tracksim.pin('before')) === true, 'pin');
  assert(await page.evaluate(() => window.tracksim.setParam('mu_y', 0.3)) === true, 'setParam');
  await page.waitForTimeout(500);
  const st = await state(page);
  assert(st.theme === 'light', 'theme ' + st.theme);
  const pin = st.colours.before, bg = st.colours.background;
  assert(pin && bg, 'colours ' + JSON.stringify(st.colours));
  assert(contrast(pin, bg) >= 3, `pin ${pin} on ${bg}: contrast ${contrast(pin, bg).toFixed(2)}`);
  // and it is on screen: pixels of the pin's colour inside the X-Y plot
  const rect = st.ui_rects['path-plot'];
  assert(rect, 'no path-plot rect');
  const shot = pngPixels(await page.screenshot({ path: join(artefacts, 'pinned-light.png') }));
  const dpr = shot.width / 1280;
  let hits = 0;
  for (let y = Math.ceil(rect[1] * dpr); y < (rect[1] + rect[3]) * dpr && y < shot.height; y += 1)
    for (let x = Math.ceil(rect[0] * dpr); x < (rect[0] + rect[2]) * dpr && x < shot.width; x += 1) {
      const c = shot.at(x, y);
      if (Math.abs(c[0] - pin[0]) + Math.abs(c[1] - pin[1]) + Math.abs(c[2] - pin[2]) < 60) hits++;
    }
  assert(hits > 50, `only ${hits} pixels of the pin's colour in the plot`);
  // measured runs and teaching overlays never share a colour
  const teaching = ['thrust', 'resistance', 'lateral friction', 'd_s', 'centre of rotation'].map(k => String(st.colours[k]));
  for (const e of st.errors) assert(!teaching.includes(String(st.colours[e.name])), `${e.name} in a teaching colour`);
  await page.evaluate(() => window.tracksim.setTheme('dark'));
});

await check('tabs, lessons, presenter mode and the page keys of a presentation remote', async () => {
  const tabs = await page.evaluate(() => window.tracksim.tabs());
  assert(tabs.length === 10 && tabs.includes('time-series') && tabs.includes('patch'), 'tabs ' + tabs);
  for (const t of tabs) {
    assert(await page.evaluate(n => window.tracksim.setTab(n), t) === true, 'setTab ' + t);
    await page.waitForTimeout(150);
    const st = await state(page);
    assert(st.tab === t, `tab ${st.tab} after setTab(${t})`);
    assert(st.ui_rects[`${t}-plot`], `no ${t}-plot rect`);
  }
  assert(typeof await page.evaluate(() => window.tracksim.setTab('nope')) === 'string', 'a bad tab is refused');
  const lessons = await page.evaluate(() => window.tracksim.lessons());
  assert(lessons.length >= 8, 'lessons ' + lessons);
  assert(await page.evaluate(n => window.tracksim.startLesson(n), lessons[0]) === true, 'startLesson');
  let st = await state(page);
  assert(st.lesson && st.lesson.name === lessons[0] && st.lesson.step === 0 && st.lesson.steps >= 3, 'lesson ' + JSON.stringify(st.lesson));
  assert(await page.evaluate(() => window.tracksim.lessonStep(1)) === true, 'lessonStep');
  await page.waitForTimeout(200);
  st = await state(page);
  assert(st.lesson.step === 1 && st.ui_rects['control:' + st.lesson.control], 'step 1 and its control ' + JSON.stringify(st.lesson));
  assert(typeof await page.evaluate(() => window.tracksim.lessonStep(99)) === 'string', 'a step past the end is refused');
  assert(await page.evaluate(() => window.tracksim.presenter(true)) === true, 'presenter');
  await page.waitForTimeout(300);
  st = await state(page);
  assert(st.presenter && st.text_px >= 20, `presenter text ${st.text_px} px`);
  await page.screenshot({ path: join(artefacts, 'presenter.png') });
  // a presentation remote's Page Down: the answer, then the next step; Page Up: back
  await page.evaluate(() => document.querySelector('canvas').focus());
  await page.keyboard.press('PageDown');
  await page.waitForTimeout(150);
  await page.keyboard.press('PageDown');
  await page.waitForTimeout(200);
  st = await state(page);
  assert(st.lesson.step === 2, 'Page Down twice from step 1: ' + JSON.stringify(st.lesson));
  await page.keyboard.press('PageUp');
  await page.waitForTimeout(200);
  st = await state(page);
  assert(st.lesson.step === 1, 'Page Up: ' + JSON.stringify(st.lesson));
  await page.evaluate(() => window.tracksim.presenter(false));
  await page.waitForTimeout(200);
  st = await state(page);
  assert(!st.presenter && st.text_px < 20, 'presenter off: ' + st.text_px);
});

await check('"Full screen" fills the screen and leaves it', async () => {
  // egui handles the click in its next frame, within the click's user activation
  const clickRect = async (name) => {
    const r = (await state(page)).ui_rects[name];
    assert(r, 'no rect for ' + name);
    await page.mouse.move(r[0] + r[2] / 2, r[1] + r[3] / 2);
    await page.waitForTimeout(300);
    await page.mouse.down();
    await page.waitForTimeout(100);
    await page.mouse.up();
  };
  await clickRect('fullscreen');
  await page.waitForFunction(() => document.fullscreenElement !== null, null, { timeout: 5000 });
  await page.waitForTimeout(500);
  await clickRect('fullscreen');
  await page.waitForFunction(() => document.fullscreenElement === null, null, { timeout: 5000 });
});

await check('a shared link restores the same end point', () => linkRestoresEnd(page, url => openApp(url, 'a shared link')));

const fitTiming = {};
await check('a fit in the browser recovers mu_y (timed)', async () => {
  // the "measurement": the native CLI's run with mu_y = 0.45 (same model, bit-identical core)
  const cli = resolve('target/release/tracksim');
  const out = execFileSync(cli, ['simulate', '--preset', 'paper-a-right-turn', '--set', 'mu_y=0.45', '--out-dt', '0.1']).toString();
  const csv = out.trim().split('\n').map(l => l.split(',').slice(0, 3).join(',')).join('\n') + '\n';
  await page.evaluate(() => window.tracksim.loadPreset('paper-a-right-turn'));
  const n = (await state(page)).errors.length;
  const loaded = await page.evaluate(t => window.tracksim.loadCsv(t, 'mu_y_045.csv'), csv);
  assert(loaded === true, 'load: ' + loaded);
  const answer = await page.evaluate(i => window.tracksim.fit('mu_y', i), n);
  const doc = JSON.parse(answer);
  const mu = doc.result.params.find(p => p.key === 'mu_y').value;
  assert(Math.abs(mu - 0.45) < 0.01, 'fitted mu_y ' + mu);
  fitTiming.ms = doc.ms; fitTiming.simulations = doc.result.simulations;
  console.log(`timing: fit of mu_y and the clock offset ${doc.ms.toFixed(0)} ms (${doc.result.simulations} runs)`);
});

const slipTiming = {};
await check('a slip table loads and a six-key slip fit finishes (timed against 5 s)', async () => {
  const table = await readFile(resolve('data/maxxii-indoor/slip-train.csv'), 'utf8');
  await page.evaluate(() => window.tracksim.loadPreset('maxxii-indoor-turn'));
  // the preset carries its fit to this table: start from the generic values, those of
  // presets::MAXXII_GENERIC_START (a page has no other way to them)
  for (const [k, v] of [['phi', 0.5404], ['K', 0.005], ['mu_x', 0.05], ['e_cp', 0], ['x_ref', 0], ['y_ref', 0]]) {
    const ok = await page.evaluate(([k, v]) => window.tracksim.setParam(k, v), [k, v]);
    assert(ok === true, `setParam ${k}: ${ok}`);
  }
  const loaded = await page.evaluate(t => window.tracksim.loadCsv(t, 'slip-train.csv'), table);
  assert(loaded === true, 'load: ' + loaded);
  const st = await state(page);
  assert(st.slip && st.slip.rows === 135 && st.slip.score, 'slip state ' + JSON.stringify(st.slip));
  assert(st.tab === 'slip', 'a slip table opens the slip view, not ' + st.tab);
  const doc = JSON.parse(await page.evaluate(() => window.tracksim.slipFit('phi,K,mu_x,k_v,e_cp,x_ref')));
  assert(doc.result && doc.result.rms_after_m < doc.result.rms_before_m, 'fit ' + JSON.stringify(doc).slice(0, 300));
  slipTiming.ms = doc.ms; slipTiming.table_solves = doc.result.simulations;
  console.log(`timing: slip fit of 6 keys to 135 rows ${doc.ms.toFixed(0)} ms (${doc.result.simulations} table solves)`);
  timed(doc.ms, 5000, 'ms', 'the slip fit');
});

await check('a segmented log opens split by its window column, each segment with its figures and its start chosen, its columns chosen again', () => segmentedLogSplits(page));

const timing = { first_frame_ms: firstFrames, recompute_ms: [], frame_ms: [], fit: fitTiming, slip_fit: slipTiming, paper_b_ms: {}, big_log: {} };
await check('paper B presets appear (timed against 0.3 s)', async () => {
  for (const name of ['paper-b-pivot-turn-v1', 'paper-b-single-side-turn-v1', 'paper-b-straight-v3']) {
    const ms = await page.evaluate(async n => {
      const t0 = performance.now();
      const ok = window.tracksim.loadPreset(n);
      if (ok !== true) return 'load: ' + ok;
      for (;;) {
        const st = JSON.parse(window.tracksim.state());
        if (st.end && st.end.t >= 10 - 1e-9) return performance.now() - t0;
        if (performance.now() - t0 > 10000) return 'not finished after 10 s';
        await new Promise(r => requestAnimationFrame(r));
      }
    }, name);
    assert(typeof ms === 'number', name + ': ' + ms);
    timing.paper_b_ms[name] = ms;
    timed(ms, 300, 'ms', `${name} on screen after`);
  }
});

await check('a 1 M-row log loads and the page stays responsive while dragging (timed against 3 s and 16 ms a frame)', async () => {
  await page.evaluate(() => window.tracksim.loadPreset('paper-a-right-turn'));
  const r = await page.evaluate(async () => {
    // 1 000 000 rows at 1 kHz along the run's circle (40 MB of text)
    const rows = ['t,x,y'];
    for (let k = 0; k < 1000000; k++) {
      const t = k * 1e-5;
      rows.push(`${t},${0.79 * t},${-0.001 * t}`);
    }
    const text = rows.join('\n');
    const t0 = performance.now();
    const ok = window.tracksim.loadCsv(text, 'big.csv');
    const load_ms = performance.now() - t0;
    return { ok, load_ms };
  });
  assert(r.ok === true, 'load: ' + r.ok);
  timing.big_log.load_ms = r.load_ms;
  timed(r.load_ms, 3000, 'ms', 'loading 1 M rows');
  const frames = [];
  for (let k = 0; k < 20; k++) {
    await page.evaluate(v => window.tracksim.setParam('mu_y', v), 0.5 + 0.002 * k);
    await page.evaluate(() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r))));
    const st = JSON.parse(await page.evaluate(() => window.tracksim.state()));
    frames.push([st.frame_ms, st.frame_figures_ms]);
  }
  // a frame spends a share of the interval between frames on the log's error figures (the
  // app's errorBudgetMs: more where a software renderer draws a few frames a second): the
  // frame's own work is timed apart, and at 60 Hz it would add the figures' budget there
  const med = median(frames.map(([f]) => f));
  const own = median(frames.map(([f, e]) => f - e));
  const share = median(frames.map(([, e]) => e));
  timing.big_log.median_frame_ms = med;
  timing.big_log.median_own_frame_ms = own;
  console.log(`timing: frames with the 1 M-row overlay on screen: median ${med.toFixed(1)} ms (${share.toFixed(1)} ms of it on the error figures), max ${Math.max(...frames.map(([f]) => f)).toFixed(1)} ms`);
  const budget60 = await page.evaluate(() => window.tracksim.errorBudgetMs(1000 / 60));
  timed(own + budget60, 16, 'ms', `the median frame with the 1 M-row overlay at 60 Hz (its own work and the figures' ${budget60.toFixed(1)} ms)`);
  // the error figures arrive across frames once the slider stops (a share of each frame)
  const waited = await page.evaluate(async () => {
    const t0 = performance.now();
    for (;;) {
      const st = JSON.parse(window.tracksim.state());
      if (!st.errors_pending) return { ms: performance.now() - t0, big: st.errors[st.errors.length - 1], frame_ms: st.frame_ms };
      if (performance.now() - t0 > 60000) return { ms: -1 };
      await new Promise(r => requestAnimationFrame(r));
    }
  });
  assert(waited.ms >= 0, 'error figures of the big log never arrived');
  timing.big_log.errors_ms = waited.ms;
  console.log(`timing: error figures of the 1 M-row log after ${waited.ms.toFixed(0)} ms, summed across frames`);
  assert(waited.big.trajectory && waited.big.trajectory.points > 0, 'error figures of the big log: ' + JSON.stringify(waited.big));
});
await check('live recompute of paper A (timed against 1 ms, median of 40 slider moves)', async () => {
  await page.evaluate(() => window.tracksim.loadPreset('paper-a-right-turn'));
  const figures = [];
  for (let k = 0; k < 40; k++) {
    await page.evaluate(v => window.tracksim.setParam('mu_y', v), 0.4 + 0.005 * k);
    await page.evaluate(() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r))));
    const s = await state(page);
    timing.recompute_ms.push(s.recompute_ms); timing.frame_ms.push(s.frame_ms);
    figures.push(s.frame_figures_ms);
  }
  timing.median_recompute_ms = median(timing.recompute_ms);
  timing.median_frame_ms = median(timing.frame_ms);
  timing.median_total_ms = timing.median_recompute_ms + timing.median_frame_ms;
  // the 1 M-row log is still on screen: its error figures take their share of each frame
  console.log(`timing: recompute ${timing.median_recompute_ms.toFixed(2)} ms + frame ${timing.median_frame_ms.toFixed(2)} ms (medians of 40; ${median(figures).toFixed(2)} ms of the frame on the 1 M-row log's error figures)`);
  timed(timing.median_recompute_ms, 1, 'ms', "paper A's live recompute (median)");
  await writeFile(join(artefacts, 'timing.json'), JSON.stringify(timing, null, 1));
});

await check('driving live: keys and a gamepad steer (frames timed against 16 ms)', async () => {
  // a page of its own: the 1 M-row log of the checks above is not on it
  const page = await openApp(base, 'driving');
  await page.evaluate(() => window.tracksim.loadPreset('paper-a-right-turn'));
  // a stand-in gamepad the page reads through navigator.getGamepads(), as a real one
  await page.evaluate(() => { window.__pad = null; navigator.getGamepads = () => [window.__pad]; });
  const started = await page.evaluate(() => window.tracksim.drive());
  assert(started === true, 'drive: ' + started);
  await page.evaluate(() => document.querySelector('canvas').focus());
  await page.keyboard.down('ArrowUp');
  const drove = await page.evaluate(async () => {
    const frames = []; let last = null; const sources = new Set();
    for (let k = 0; k < 150; k++) {
      await new Promise(r => requestAnimationFrame(r));
      const st = JSON.parse(window.tracksim.state());
      if (k >= 10) frames.push(st.frame_ms);
      if (st.drive) { last = st.drive; sources.add(st.drive.source); }
    }
    return { frames, last, sources: [...sources] };
  });
  await page.keyboard.up('ArrowUp');
  assert(drove.last && drove.last.running, 'not driving: ' + JSON.stringify(drove.last));
  assert(drove.sources.includes('keyboard'), 'the keys did not reach the transmitter: ' + drove.sources);
  assert(Math.hypot(drove.last.pose[0], drove.last.pose[1]) > 0.05, 'the vehicle did not move: ' + JSON.stringify(drove.last));
  console.log('slow frames (index: ms): ' + drove.frames.map((v, k) => [k, v]).filter(x => x[1] > 10).map(x => `${x[0]}: ${x[1].toFixed(1)}`).join(', '));
  const f = [...drove.frames].sort((x, y) => x - y);
  const q = p => f[Math.min(f.length - 1, Math.floor(p * f.length))];
  timing.drive = { median_frame_ms: q(0.5), p95_frame_ms: q(0.95), max_frame_ms: f[f.length - 1], frames: f.length, t_s: drove.last.t };
  console.log(`timing: frames while driving: median ${q(0.5).toFixed(1)} ms, 95 % ${q(0.95).toFixed(1)} ms, max ${f[f.length - 1].toFixed(1)} ms (${f.length} frames, ${drove.last.t.toFixed(2)} s driven)`);
  timed(q(0.95), 16, 'ms', 'the 95th percentile of the frames while driving');
  // the gamepad: left stick full forward, right stick full right
  const pad = await page.evaluate(async () => {
    window.__pad = { id: 'stand-in', connected: true, mapping: 'standard', axes: [0, -1, 1, 0], buttons: [] };
    let st;
    for (let k = 0; k < 30; k++) { await new Promise(r => requestAnimationFrame(r)); st = JSON.parse(window.tracksim.state()); }
    window.__pad = null;
    return st.drive;
  });
  assert(pad.source === 'gamepad' && pad.bytes[1] !== 128 && pad.bytes[0] !== 128, 'gamepad: ' + JSON.stringify(pad));
  await writeFile(join(artefacts, 'timing.json'), JSON.stringify(timing, null, 1));
  await page.close();
});

// one device pixel a CSS pixel: Chromium's emulated device scale factor does not reach
// ResizeObserver's devicePixelContentBoxSize (microsoft/playwright#18591), which eframe sizes the
// canvas by, so an emulated 3x phone lays egui out in a third of its width; a real one does not
await check('on a phone (390 x 844 CSS px, touch): the page fits, a tap unfolds the controls and a tap on a slider moves it', async () => {
  const phone = await chromium.launch({ executablePath: process.env.CHROMIUM || '/usr/bin/chromium', args: flags, headless: true });
  try {
    const ctx = await phone.newContext({ viewport: { width: 390, height: 844 }, deviceScaleFactor: 1, isMobile: true, hasTouch: true });
    const p = await ctx.newPage();
    const errors = [];
    p.on('console', m => { if (m.type() === 'error') errors.push(m.text()); });
    p.on('pageerror', e => errors.push(String(e)));
    await p.goto(base);
    await p.waitForFunction(() => window.tracksim && JSON.parse(window.tracksim.state()).end, null, { timeout: 120000 });
    await frames(p, 10);
    const fit = await p.evaluate(() => {
      const c = document.getElementById('the_canvas_id').getBoundingClientRect();
      return { scroll: document.documentElement.scrollWidth, inner: window.innerWidth, w: c.width, h: c.height };
    });
    assert(fit.scroll <= fit.inner && Math.abs(fit.w - fit.inner) < 1, 'the page does not fit the phone: ' + JSON.stringify(fit));
    assert(fit.h > 800, 'the canvas does not fill the phone: ' + JSON.stringify(fit));
    let st = await state(p);
    const toggle = st.ui_rects['controls-toggle'];
    assert(toggle && !st.ui_rects['control:mu_y'], 'the controls are not folded on a phone: ' + Object.keys(st.ui_rects));
    await p.touchscreen.tap(toggle[0] + toggle[2] / 2, toggle[1] + toggle[3] / 2);
    await frames(p, 10);
    st = await state(p);
    const key = Object.keys(st.ui_rects).filter(k => k.startsWith('control:'))
      .sort((a, b) => st.ui_rects[a][1] - st.ui_rects[b][1])
      .find(k => st.params[k.slice(8)] !== undefined && st.ui_rects[k][1] > toggle[1] + toggle[3]);
    assert(key, 'a tap did not unfold the controls: ' + Object.keys(st.ui_rects));
    const rect = st.ui_rects[key], name = key.slice(8), before = st.params[name];
    // a slider's rect starts with its 100 px rail: tap a quarter of the way along it
    await p.touchscreen.tap(rect[0] + Math.min(25, rect[2] / 8), rect[1] + rect[3] / 2);
    await frames(p, 10);
    const after = (await state(p)).params[name];
    assert(after !== before, `a tap on ${name}'s slider left it at ${before}`);
    assert(errors.length === 0, 'console errors: ' + errors.join(' | '));
    await p.screenshot({ path: join(artefacts, 'phone.png') });
  } finally {
    await phone.close();
  }
});

await browser.close();
await rm(userDir, { recursive: true, force: true });
server.close();
process.exit(finish('Chromium'));
