// What the browser test and the start-up timing share: Debian's chromium
// through playwright-core (never a downloaded browser), the flags of each
// graphics path, a page that records every console error, and a PNG decoder
// for looking at screenshots' pixels.
import { chromium } from "playwright-core";
import { existsSync } from "node:fs";
import { inflateSync } from "node:zlib";

/** The browser: Debian's package (`apt-get install chromium`), or $CHROMIUM. */
export const CHROMIUM = process.env.CHROMIUM ?? "/usr/bin/chromium";

const BASE_FLAGS = [
  "--no-sandbox",
  "--no-first-run",
  "--disable-background-networking",
  "--disable-component-update",
  "--disable-sync",
  "--disable-quic",
];

/**
 * The graphics paths, each with the query that makes the app use it, the
 * backend it picks by itself, and the browser flags it needs. Headless Chromium draws WebGL2 through SwiftShader
 * as it is; WebGPU only on SwiftShader's Vulkan (without these flags its
 * canvas stays blank without an error).
 */
export const PATHS = {
  // Without the WebGPU flags this browser has no WebGPU adapter: the app's
  // default (`auto`) then falls back to WebGL2.
  webgl: { backend: "webgl2", auto: "webgl2", query: "backend=webgl", flags: [] },
  webgpu: {
    backend: "webgpu",
    auto: "webgpu",
    query: "backend=webgpu",
    flags: [
      "--enable-unsafe-webgpu",
      "--enable-features=Vulkan",
      "--use-vulkan=swiftshader",
      "--use-angle=swiftshader",
    ],
  },
};

/** Launches headless chromium (a fresh profile each time) for `path` ("webgl" or "webgpu"). */
export async function launch(path) {
  if (!existsSync(CHROMIUM)) {
    throw new Error(`no browser at ${CHROMIUM}: apt-get install chromium (or set CHROMIUM)`);
  }
  return chromium.launch({
    executablePath: CHROMIUM,
    headless: true,
    args: [...BASE_FLAGS, ...PATHS[path].flags],
  });
}

/**
 * A page of `browser` at 1280×720 that records console errors (and eframe's
 * `log::error!`, which it sends to console.warn as "ERROR: …"), page errors,
 * failed requests and HTTP errors into `page.problems`.
 */
export async function newPage(browser, { colorScheme = "light" } = {}) {
  const context = await browser.newContext({
    viewport: { width: 1280, height: 720 },
    deviceScaleFactor: 1,
    colorScheme,
  });
  await context.grantPermissions(["clipboard-read", "clipboard-write"]).catch(() => {});
  const page = await context.newPage();
  page.problems = [];
  page.logs = [];
  page.on("console", (msg) => {
    const text = msg.text();
    page.logs.push(`${msg.type()}: ${text}`);
    if (msg.type() === "error" || (msg.type() === "warning" && text.startsWith("ERROR"))) {
      page.problems.push(`console ${msg.type()}: ${text}`);
    }
  });
  page.on("pageerror", (e) => page.problems.push(`page error: ${e.message}`));
  page.on("requestfailed", (r) => page.problems.push(`request failed: ${r.url()} ${r.failure()?.errorText}`));
  page.on("response", (r) => {
    if (r.status() >= 400) page.problems.push(`HTTP ${r.status()}: ${r.url()}`);
  });
  return page;
}

/** Waits until the page reports `running` (or `failed`, which throws with the page's message). */
export async function waitRunning(page, timeout = 90_000) {
  const handle = await page.waitForFunction(
    () => ["running", "failed"].includes(document.documentElement.dataset.slewsway),
    null,
    { timeout, polling: 50 },
  );
  await handle.dispose();
  const state = await page.evaluate(() => document.documentElement.dataset.slewsway);
  if (state === "failed") {
    const text = await page.evaluate(() => document.getElementById("slewsway-error")?.textContent);
    throw new Error(`the page reports a failure: ${text}`);
  }
  return Number(await page.evaluate(() => document.documentElement.dataset.firstFrameMs));
}

/** Decodes an 8-bit, non-interlaced PNG (what Chromium's screenshots are) into RGBA. */
export function decodePng(buf) {
  if (buf.readUInt32BE(0) !== 0x89504e47) throw new Error("not a PNG");
  let pos = 8;
  let width = 0;
  let height = 0;
  let colorType = 0;
  const idat = [];
  while (pos < buf.length) {
    const len = buf.readUInt32BE(pos);
    const type = buf.toString("ascii", pos + 4, pos + 8);
    const data = buf.subarray(pos + 8, pos + 8 + len);
    if (type === "IHDR") {
      width = data.readUInt32BE(0);
      height = data.readUInt32BE(4);
      colorType = data[9];
      if (data[8] !== 8 || data[12] !== 0) throw new Error("only 8-bit, non-interlaced PNGs");
    } else if (type === "IDAT") {
      idat.push(data);
    } else if (type === "IEND") {
      break;
    }
    pos += 12 + len;
  }
  const channels = { 0: 1, 2: 3, 4: 2, 6: 4 }[colorType];
  if (!channels) throw new Error(`PNG colour type ${colorType} not handled`);
  const raw = inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  const rgba = Buffer.alloc(width * height * 4);
  let prev = Buffer.alloc(stride);
  for (let y = 0; y < height; y++) {
    const filter = raw[y * (stride + 1)];
    const line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    const cur = Buffer.alloc(stride);
    for (let x = 0; x < stride; x++) {
      const a = x >= channels ? cur[x - channels] : 0;
      const b = prev[x];
      const c = x >= channels ? prev[x - channels] : 0;
      let v = line[x];
      if (filter === 1) v += a;
      else if (filter === 2) v += b;
      else if (filter === 3) v += (a + b) >> 1;
      else if (filter === 4) {
        const p = a + b - c;
        const pa = Math.abs(p - a);
        const pb = Math.abs(p - b);
        const pc = Math.abs(p - c);
        v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      cur[x] = v & 255;
    }
    for (let x = 0; x < width; x++) {
      const o = (y * width + x) * 4;
      const i = x * channels;
      if (channels >= 3) {
        rgba[o] = cur[i];
        rgba[o + 1] = cur[i + 1];
        rgba[o + 2] = cur[i + 2];
        rgba[o + 3] = channels === 4 ? cur[i + 3] : 255;
      } else {
        rgba[o] = rgba[o + 1] = rgba[o + 2] = cur[i];
        rgba[o + 3] = channels === 2 ? cur[i + 1] : 255;
      }
    }
    prev = cur;
  }
  return { width, height, data: rgba };
}
