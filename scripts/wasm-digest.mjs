// Prints the golden digests computed by the wasm32 build of tracksim-core, one hex per line.
import { readFileSync } from 'node:fs';
const bytes = readFileSync(process.argv[2]);
const { instance } = await WebAssembly.instantiate(bytes, {});
const n = instance.exports.golden_count();
for (let i = 0; i < n; i++) {
  const d = BigInt.asUintN(64, instance.exports.golden_digest(i));
  console.log('0x' + d.toString(16).padStart(16, '0'));
}
