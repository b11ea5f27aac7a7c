// Size and start-up of web builds, side by side (scripts/wasm-size.sh runs it).
//
//   node web/first-frame.mjs [--runs N] NAME=DIR [NAME=DIR …]
//
// For each build: the .wasm raw and gzipped (level 9), and the time from
// navigation to the first painted frame in headless chromium (what the page
// reports as data-first-frame-ms), median of N page loads in fresh browser
// contexts, on WebGL2 and on WebGPU; ratios against the build named "bare".
import { readFileSync } from "node:fs";
import { join, resolve } from "node:path";
import { gzipSync } from "node:zlib";
import { PATHS, launch, newPage, waitRunning } from "./browser.mjs";
import { serve } from "./serve.mjs";

const args = process.argv.slice(2);
let runs = 5;
const builds = [];
for (let i = 0; i < args.length; i++) {
  if (args[i] === "--runs") runs = Number(args[++i]);
  else {
    const [name, dir] = args[i].split("=");
    builds.push({ name, dir: resolve(dir) });
  }
}
if (builds.length === 0) {
  console.error("usage: node web/first-frame.mjs [--runs N] NAME=DIR [NAME=DIR …]");
  process.exit(2);
}

const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};

for (const b of builds) {
  const wasm = readFileSync(join(b.dir, "slewsway_bg.wasm"));
  b.raw = wasm.length;
  b.gzip = gzipSync(wasm, { level: 9 }).length;
  b.ms = {};
}

for (const path of Object.keys(PATHS)) {
  const browser = await launch(path);
  try {
    for (const b of builds) {
      const server = await serve(b.dir, 0);
      const url = `http://127.0.0.1:${server.address().port}/?plots=none&${PATHS[path].query}`;
      const times = [];
      for (let r = 0; r < runs; r++) {
        const page = await newPage(browser);
        await page.goto(url);
        times.push(await waitRunning(page));
        if (page.problems.length) throw new Error(`${b.name} on ${path}: ${page.problems.join("; ")}`);
        await page.context().close();
      }
      b.ms[path] = median(times);
      server.close();
    }
  } finally {
    await browser.close();
  }
}

const bare = builds.find((b) => b.name === "bare");
const mb = (n) => `${(n / 1e6).toFixed(2)} MB`;
const ms = (n) => `${n.toFixed(0)} ms`;
/** `value` as text, with its ratio to the bare build's. */
const cell = (b, get, fmt) => {
  const x = get(b);
  return bare && b !== bare ? `${fmt(x)} (${(x / get(bare)).toFixed(2)}×)` : fmt(x);
};
const rows = [
  ["build", ".wasm", "gzip -9", "first frame WebGL2", "first frame WebGPU"],
  ...builds.map((b) => [
    b.name,
    cell(b, (b) => b.raw, mb),
    cell(b, (b) => b.gzip, mb),
    cell(b, (b) => b.ms.webgl, ms),
    cell(b, (b) => b.ms.webgpu, ms),
  ]),
];
const widths = rows[0].map((_, i) => Math.max(...rows.map((r) => r[i].length)));
console.log(`\nweb builds: size, and time from navigation to the first painted frame in headless chromium (median of ${runs} loads)`);
for (const r of rows) console.log(r.map((c, i) => c.padEnd(widths[i])).join("   ").trimEnd());
if (bare) {
  for (const b of builds.filter((b) => b !== bare)) {
    const r = b.gzip / bare.gzip;
    console.log(`${b.name}: ${r.toFixed(2)}× the bare app's gzipped size (target ≤ 1.5×): ${r <= 1.5 ? "met" : "NOT met"}`);
  }
}
