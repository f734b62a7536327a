// What the browser tests share: a static server of dist/ on 127.0.0.1, named checks with one
// closing line "browser: N passed, N failed", assertions, how blank a screenshot is, and the
// logs they load.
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
