// What the browser tests share: a static server of dist/ on 127.0.0.1, named checks with one
// closing line "browser: N passed, N failed", assertions, how blank a screenshot is, the logs
// they load, and the checks both browsers run (written against `page.evaluate` alone, which
// playwright's and puppeteer's pages share).
import { createServer } from 'node:http';
import { readFile } from 'node:fs/promises';
import { extname, join, resolve } from 'node:path';
import { inflateSync } from 'node:zlib';

const types = { '.html': 'text/html', '.js': 'text/javascript', '.wasm': 'application/wasm', '.svg': 'image/svg+xml', '.css': 'text/css' };

// Serve the files under `root` (index.html at /): { base, close }.
export async function serve(root) {
  const server = createServer(async (req, res) => {
    const path = decodeURIComponent(new URL(req.url, 'http://x').pathname);
    const file = join(root, path === '/' ? 'index.html' : path);
    if (!file.startsWith(root)) { res.writeHead(403); res.end(); return; }
    try {
      const body = await readFile(file);
      res.writeHead(200, { 'content-type': types[extname(file)] || 'application/octet-stream' });
      res.end(body);
    } catch { res.writeHead(404); res.end(); }
  });
  await new Promise(r => server.listen(0, '127.0.0.1', r));
  return { base: `http://127.0.0.1:${server.address().port}/`, close: () => server.close() };
}

// Named checks run in turn: each prints `ok` or `FAIL` with its time; `finish(label)` prints the
// closing line and gives the exit status.
export function checks() {
  const results = [];
  return {
    async check(name, fn) {
      const t0 = Date.now();
      try { await fn(); results.push([name, true]); console.log(`ok   ${name} (${Date.now() - t0} ms)`); }
      catch (e) { results.push([name, false]); console.log(`FAIL ${name}: ${e.stack || e}`); }
    },
    finish(label) {
      const passed = results.filter(r => r[1]).length;
      console.log(`browser: ${passed} passed, ${results.length - passed} failed${label ? ` (${label})` : ''}`);
      return passed === results.length ? 0 : 1;
    },
  };
}

export function assert(cond, msg) { if (!cond) throw new Error(msg); }

// Fraction of non-zero bytes in a PNG's filtered scanlines: ~0 for a blank, single-colour image.
export function pngBusyness(png) {
  let off = 8; const idat = [];
  while (off < png.length) {
    const len = png.readUInt32BE(off); const type = png.toString('ascii', off + 4, off + 8);
    if (type === 'IDAT') idat.push(png.subarray(off + 8, off + 8 + len));
    off += 12 + len;
  }
  const raw = inflateSync(Buffer.concat(idat));
  let nz = 0; for (const b of raw) if (b !== 0) nz++;
  return nz / raw.length;
}

// The header and first `n` windows (40 rows each) of the Warthog's training log.
export async function warthogWindows(n) {
  const text = await readFile(resolve('data/warthog-drive/windows-train.csv'), 'utf8');
  return text.split('\n').slice(0, 1 + 40 * n).join('\n') + '\n';
}

// The page's `window.tracksim.state()`, parsed.
export const state = page => page.evaluate(() => JSON.parse(window.tracksim.state()));

// Wait for the page's next `n` animation frames (egui reads input and draws once a frame).
export const frames = (page, n) => page.evaluate(async n => { for (let k = 0; k < n; k++) await new Promise(r => requestAnimationFrame(r)); }, n);

// A shared link opened in a new page (by `openApp(url)`) restores the same end point.
export async function linkRestoresEnd(page, openApp) {
  await page.evaluate(() => window.tracksim.loadPreset('paper-a-left-turn'));
  await page.evaluate(() => window.tracksim.setParam('K', 0.01));
  const end = (await state(page)).end;
  const link = await page.evaluate(() => window.tracksim.link());
  assert(link.includes('#s='), 'link ' + link);
  const other = await openApp(link);
  const end2 = (await state(other)).end;
  assert(Math.abs(end.x - end2.x) < 1e-12 && Math.abs(end.y - end2.y) < 1e-12, JSON.stringify([end, end2]));
  await other.close();
}

// Three Warthog windows open split by their `window` column, driven by the measured wheel speeds,
// every segment's figures and their summary in `state().segments` within 30 s.
export async function segmentedLogSplits(page) {
  await page.evaluate(() => window.tracksim.loadPreset('warthog'));
  const loaded = await page.evaluate(t => window.tracksim.loadCsv(t, 'windows.csv'), await warthogWindows(3));
  assert(loaded === true, 'load: ' + loaded);
  const figures = () => page.evaluate(async () => {
    const t0 = performance.now();
    for (;;) {
      const s = JSON.parse(window.tracksim.state()).segments;
      if (s && s.figures_done === 1) return true;
      if (performance.now() - t0 > 30000) return false;
      await new Promise(r => requestAnimationFrame(r));
    }
  });
  assert(await figures(), 'the segments\' figures did not arrive in 30 s');
  const st = await state(page);
  const s = st.segments;
  assert(st.tab === 'segments' && s.column === 'window' && s.segments === 3 && s.drive === 'measured' && s.placement === 'run-from-log', 'segments ' + JSON.stringify(s));
  const median = s.summary && s.summary.end_error_m.median;
  assert(median > 0 && median < 2, 'median end error ' + median);
  // started at the controls' start (standing) instead, the moving windows are predicted far
  // worse; a start the core does not know is refused
  const refused = await page.evaluate(() => window.tracksim.segmentStart('nowhere'));
  assert(typeof refused === 'string' && refused.includes('run-from-log'), 'segmentStart answered ' + refused);
  assert(await page.evaluate(() => window.tracksim.segmentStart('align-start')) === true, 'align-start refused');
  assert(await figures(), 'the figures from the controls\' start did not arrive in 30 s');
  const standing = (await state(page)).segments;
  assert(standing.placement === 'align-start' && standing.summary.end_error_m.median > 2 * median,
    'from the controls\' start: ' + JSON.stringify(standing.summary));
  assert(await page.evaluate(() => window.tracksim.segmentStart('run-from-log')) === true, 'run-from-log refused');
  assert(await figures(), 'the figures from the segments\' states did not arrive in 30 s');
  // its columns chosen again from another tab: the segments view shows the picker, and the
  // study is read again with the commanded speeds as the wheel speeds, split as before
  await page.evaluate(() => window.tracksim.setTab('path'));
  const again = await page.evaluate(() => window.tracksim.segmentColumnsAgain());
  assert(again === true, 'segmentColumnsAgain answered ' + again);
  const waiting = await state(page);
  const p = waiting.pending_columns;
  assert(waiting.tab === 'segments' && p && p.replaces_segments === true && p.segment_by === 'window', 'pending: ' + JSON.stringify(p));
  const read = await page.evaluate(() => window.tracksim.chooseColumns('w_l=cmd_left,w_r=cmd_right'));
  assert(read === true, 'chooseColumns answered ' + read);
  const after = await state(page);
  assert(after.pending_columns === null && after.segments.segments === 3 && after.segments.column === 'window', 'after: ' + JSON.stringify(after.segments));
}
