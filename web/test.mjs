// The browser test of the web build (web/build.sh → web/dist), run by
// scripts/test.sh: Debian's chromium, headless, once on WebGL2 and once on
// WebGPU (both through SwiftShader).
//
//   node web/test.mjs [--dist DIR] [--path webgl|webgpu] [--shots DIR]
//
// Each path: serve DIR on 127.0.0.1, open the page, wait for the app to
// report that it runs, and check
//   0. with no backend in the address it picks WebGPU where the browser has
//      it (the WebGPU run), WebGL2 where it has not (the WebGL2 run); the
//      checks below force the path's backend (backend=webgl / backend=webgpu);
//   1. the canvas shows the scene (pixels: the scene's background colour over
//      a large area, the boom's colour, the cable's), and a paused scene holds still;
//   2. typing a cable length into the sidebar restarts the run with it and
//      changes the picture; dragging the sway slider changes it again;
//   3. a URL with parameters sets them (read back from the app, and from the
//      address bar it rewrites), and invalid values are shown and ignored;
//   4. "Copy link" puts the page's address on the clipboard;
//   5. "Save animation" offers the last seconds of the view as a GIF download;
// and fail on any console error, page error or failed request.
import { mkdir, readFile, writeFile } from "node:fs/promises";
import { join, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import { PATHS, decodePng, launch, newPage, waitRunning } from "./browser.mjs";
import { serve } from "./serve.mjs";

const here = fileURLToPath(new URL(".", import.meta.url));
const args = process.argv.slice(2);
const opt = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : fallback;
};
const dist = resolve(opt("--dist", join(here, "dist")));
const shots = opt("--shots", null);
const paths = opt("--path", null) ? [opt("--path")] : ["webgl", "webgpu"];

let passed = 0;
let failed = 0;

function check(cond, what) {
  if (!cond) throw new Error(what);
}

/**
 * The longest a frame's update may take while the amplitude curve is computed,
 * ms. Computed 8 ms a frame, the longest update measured 16 ms (WebGL2) and
 * 23 ms (WebGPU); the whole curve in one frame took 165 ms.
 */
const UPDATE_LIMIT_MS = 100;

const sleep = (ms) => new Promise((ok) => setTimeout(ok, ms));

async function state(page) {
  const text = await page.evaluate(() => window.slewsway?.state_json() ?? "");
  return text ? JSON.parse(text) : null;
}

/** Waits until `pred(state)` holds; returns that state. */
async function until(page, pred, what, timeout = 20_000) {
  const end = Date.now() + timeout;
  let s = null;
  while (Date.now() < end) {
    s = await state(page);
    if (s && pred(s)) return s;
    await sleep(100);
  }
  throw new Error(`timed out waiting for ${what}; state: ${JSON.stringify(s)?.slice(0, 600)}`);
}

/** Waits until the app has run another frame (after an input event). */
async function nextFrame(page) {
  const n = (await state(page)).frames;
  await until(page, (s) => s.frames > n, `a frame after frame ${n}`, 5_000);
}

/** The widget list of the app (egui's accessibility tree). */
async function widgets(page) {
  await page.evaluate(() => window.slewsway.enable_probe());
  const end = Date.now() + 10_000;
  while (Date.now() < end) {
    const list = JSON.parse(await page.evaluate(() => window.slewsway.widgets_json()));
    if (list.length > 0) return list;
    await sleep(100);
  }
  throw new Error("the app reports no widgets");
}

async function find(page, pred, what) {
  const end = Date.now() + 10_000;
  let list = [];
  while (Date.now() < end) {
    list = await widgets(page);
    const w = list.find(pred);
    if (w) return w;
    await sleep(100);
  }
  const names = [...new Set(list.map((w) => `${w.role}:${w.name ?? ""}`))].slice(0, 80);
  throw new Error(`no widget ${what} among ${names.join(" | ")}`);
}

/** The widget of `role` on the same row as the label matching `name`, right of it. */
function beside(list, name, role) {
  const label = list.find((w) => w.role === "Label" && name.test(w.name ?? ""));
  check(label, `no label ${name} among ${list.length} widgets`);
  const mid = (w) => w.y + w.h / 2;
  const w = list
    .filter((w) => w.role === role && w.x > label.x && Math.abs(mid(w) - mid(label)) < 12)
    .sort((a, b) => a.x - b.x)[0];
  check(w, `no ${role} beside the label ${label.name}`);
  return w;
}

/**
 * The widget `get()` finds, scrolled into the visible part of the canvas
 * (the sidebar is a scroll area) with the mouse wheel over it.
 */
async function reveal(page, get) {
  const height = page.viewportSize().height;
  let last = null;
  for (let i = 0; i < 30; i++) {
    const w = await get();
    const mid = w.y + w.h / 2;
    // In view, and still (egui animates scrolling).
    if (mid > 40 && mid < height - 60) {
      if (last && last.x === w.x && last.y === w.y) return w;
      last = w;
      await sleep(200);
      continue;
    }
    last = null;
    await page.mouse.move(w.x + 5, height / 2);
    await page.mouse.wheel(0, mid > height / 2 ? 200 : -200);
    await sleep(300);
  }
  throw new Error("could not scroll the widget into view");
}

/**
 * The scene's light blue-grey sky and ground (src/scene.rs's palette, lit);
 * egui's panels are neutral grey in both themes, never this.
 */
const sceneish = (d, i) => d[i + 2] - d[i] >= 8 && d[i] >= 150;

/** A screenshot of the page (mouse parked off the 3D view), decoded. */
async function shot(page, name) {
  await page.mouse.move(2, 2);
  await sleep(400);
  const png = await page.screenshot();
  if (shots) await writeFile(join(shots, `${name}.png`), png);
  return decodePng(png);
}

/** The longest run of indices where `ok(i)` holds, across gaps of up to `gap` (the boom, the mast). */
function longestRun(n, ok, gap = 60) {
  const good = Array.from({ length: n }, (_, i) => ok(i));
  let best = [0, -1];
  let start = -1;
  let lastGood = -1;
  for (let i = 0; i <= n; i++) {
    if (i < n && good[i]) {
      if (start < 0 || i - lastGood > gap + 1) start = i;
      lastGood = i;
      if (lastGood - start > best[1] - best[0]) best = [start, lastGood];
    }
  }
  return best;
}

/**
 * Where the 3D view is, from its pixels: the longest run of columns, then of
 * rows, that are at least a fifth sky or ground (the mast and boom cover the
 * rest, or all of a few).
 */
function sceneBox(img) {
  const d = img.data;
  const { width: W, height: H } = img;
  const col = (x) => {
    let n = 0;
    for (let y = 0; y < H; y++) if (sceneish(d, (y * W + x) * 4)) n++;
    return n > 0.2 * H;
  };
  const [x0, x1] = longestRun(W, col);
  if (x1 < x0) return null;
  const row = (y) => {
    let n = 0;
    for (let x = x0; x <= x1; x++) if (sceneish(d, (y * W + x) * 4)) n++;
    return n > 0.2 * (x1 - x0 + 1);
  };
  const [y0, y1] = longestRun(H, row);
  return y1 < y0 ? null : { x0, y0, x1, y1 };
}

/** Pixel counts in the 3D view: sky and ground, boom (#f2b11b, shaded), mast, cable and pivot. */
function sceneStats(img) {
  const box = sceneBox(img);
  if (!box) return { box, area: 0, bg: 0, boom: 0, dark: 0 };
  const d = img.data;
  let bg = 0;
  let boom = 0;
  let dark = 0;
  for (let y = box.y0; y <= box.y1; y++) {
    for (let x = box.x0; x <= box.x1; x++) {
      const i = (y * img.width + x) * 4;
      const [r, g, b] = [d[i], d[i + 1], d[i + 2]];
      if (sceneish(d, i)) bg++;
      else if (r > 120 && r - b > 90 && g > 0.6 * r && g < 0.85 * r) boom++;
      else if (r < 130 && g < 130 && b < 140) dark++;
    }
  }
  const area = (box.x1 - box.x0 + 1) * (box.y1 - box.y0 + 1);
  return { box, area, bg, boom, dark };
}

/** Pixels that differ between two screenshots inside both 3D views. */
function changed(a, b) {
  const [p, q] = [sceneBox(a), sceneBox(b)];
  check(p && q, "no 3D view to compare");
  const box = {
    x0: Math.max(p.x0, q.x0),
    y0: Math.max(p.y0, q.y0),
    x1: Math.min(p.x1, q.x1),
    y1: Math.min(p.y1, q.y1),
  };
  let n = 0;
  for (let y = box.y0; y <= box.y1; y++) {
    for (let x = box.x0; x <= box.x1; x++) {
      const i = (y * a.width + x) * 4;
      if (
        Math.abs(a.data[i] - b.data[i]) > 24 ||
        Math.abs(a.data[i + 1] - b.data[i + 1]) > 24 ||
        Math.abs(a.data[i + 2] - b.data[i + 2]) > 24
      ) {
        n++;
      }
    }
  }
  return n;
}

function assertScene(s, what) {
  check(s.box, `${what}: no 3D scene in the canvas (no area of sky or ground colour)`);
  const w = s.box.x1 - s.box.x0 + 1;
  const h = s.box.y1 - s.box.y0 + 1;
  check(w >= 300 && h >= 250, `${what}: the 3D view is only ${w}×${h} px`);
  check(s.bg > 0.5 * s.area, `${what}: sky and ground are only ${((100 * s.bg) / s.area).toFixed(1)}% of the view`);
  check(s.bg < 0.995 * s.area, `${what}: the view is all sky and ground`);
  check(s.boom >= 60, `${what}: only ${s.boom} boom-coloured pixels`);
  check(s.dark >= 40, `${what}: only ${s.dark} dark (mast, cable, pivot) pixels`);
}

async function runPath(base, path) {
  const expected = PATHS[path];
  const browser = await launch(path);
  const results = [];
  const step = async (name, fn) => {
    try {
      await fn();
      results.push(`ok   ${path}: ${name}`);
      passed++;
    } catch (e) {
      results.push(`FAIL ${path}: ${name}: ${e.message}`);
      failed++;
      throw e;
    }
  };
  let page;
  try {
    page = await newPage(browser, { colorScheme: path === "webgl" ? "light" : "dark" });
    let firstFrame = 0;
    let before;
    let box;

    await step(`with no backend asked for, picks ${expected.auto}`, async () => {
      await page.goto(`${base}/?paused=1&plots=none`);
      await waitRunning(page);
      const s = await until(page, (s) => s.frames >= 2, "two frames");
      check(s.backend === expected.auto, `backend ${s.backend}, expected ${expected.auto}`);
    });

    await step("starts and reports its backend", async () => {
      await page.goto(`${base}/?paused=1&plots=none&${expected.query}`);
      firstFrame = await waitRunning(page);
      const s = await until(page, (s) => s.frames >= 2, "two frames");
      check(s.backend === expected.backend, `backend ${s.backend}, expected ${expected.backend}`);
      check(!s.playing, "the page asked for paused=1 but the app plays");
      check(
        await page.evaluate(() => !document.getElementById("slewsway-loading")),
        "the loading message is still there",
      );
      results.push(`     ${path}: first frame ${firstFrame.toFixed(0)} ms after navigation, adapter ${s.adapter}`);
    });

    await step("the canvas shows the scene, and holds still while paused", async () => {
      // The 3D view may need a frame or two more than the UI.
      const end = Date.now() + 20_000;
      let s;
      do {
        before = await shot(page, `${path}-1-start`);
        s = sceneStats(before);
        if (s.box && s.boom >= 60) break;
      } while (Date.now() < end);
      assertScene(s, "at start");
      box = s.box;
      const again = await shot(page, `${path}-1-again`);
      const n = changed(before, again);
      check(n <= 30, `${n} pixels changed in a paused, untouched view`);
    });

    await step("typing a cable length restarts the run and changes the picture", async () => {
      const field = beside(await widgets(page), /^Cable length/, "TextInput");
      await page.mouse.click(field.x + field.w / 2, field.y + field.h / 2);
      await page.keyboard.press("Control+A");
      await page.keyboard.type("0.4");
      await page.keyboard.press("Enter");
      const s = await until(page, (s) => s.settings.params.length === 0.4, "length = 0.4");
      check(s.settings.preset === null, "the preset should read custom after an edit");
      const after = await shot(page, `${path}-2-length`);
      const n = changed(before, after);
      check(n >= 300, `only ${n} pixels of the 3D view changed with the cable length`);
      assertScene(sceneStats(after), "after the length change");
      before = after;
    });

    await step("dragging the sway slider changes the picture", async () => {
      // Step 5 s on (shift + right arrow) so that there is sway to exaggerate.
      // (Several key presses within one frame count as one step: one at a time.)
      await page.mouse.click(box.x0 + 40, box.y1 - 40);
      for (let i = 0; i < 10 && (await state(page)).time < 4.99; i++) {
        const t = (await state(page)).time;
        await page.keyboard.press("Shift+ArrowRight");
        await until(page, (s) => s.time > t, `a step from t = ${t}`, 5_000);
      }
      check((await state(page)).time >= 4.99, "shift + right arrow did not step to t = 5 s");
      const stepped = await shot(page, `${path}-3-stepped`);
      // Frame by frame: egui sees a press and a release within one frame as a click.
      // On a loaded machine a frame can take long enough for egui to miss part of a
      // drag, so the drag is tried up to three times, the slider found anew each time.
      let s = null;
      let slider = null;
      for (let attempt = 1; attempt <= 3 && !s; attempt++) {
        slider = await reveal(page, () => widgets(page).then((l) => beside(l, /^Sway/, "Slider")));
        const y = slider.y + slider.h / 2;
        await page.mouse.move(slider.x + slider.w * 0.3, y);
        await nextFrame(page);
        await page.mouse.down();
        await nextFrame(page);
        for (let i = 1; i <= 10; i++) {
          await page.mouse.move(slider.x + slider.w * (0.3 + 0.065 * i), y);
          await nextFrame(page);
        }
        await page.mouse.up();
        await nextFrame(page);
        s = await until(page, (s) => s.settings.exaggeration >= 20, "exaggeration ≥ 20", 5_000).catch(() => null);
      }
      if (!s) {
        await shot(page, `${path}-3-sway-failed`);
        throw new Error(`three drags on ${JSON.stringify(slider)} did not raise the sway to ≥ 20; state: ${JSON.stringify(await state(page))?.slice(0, 300)}`);
      }
      const after = await shot(page, `${path}-3-sway`);
      const n = changed(stepped, after);
      check(n >= 100, `only ${n} pixels changed with the sway ×${s.settings.exaggeration.toFixed(0)}`);
    });

    await step("a URL with parameters sets them", async () => {
      const q = `preset=paper&length=0.4&view=top&model=linear&sway=20&radius=0.6&period=20&plots=none&paused=1`;
      await page.goto(`${base}/?${q}&${expected.query}`);
      await waitRunning(page);
      const s = await until(page, (s) => s.frames >= 2, "two frames");
      const p = s.settings.params;
      check(p.length === 0.4 && p.radius === 0.6, `length ${p.length}, radius ${p.radius}`);
      check(Math.abs(p.omega - (2 * Math.PI) / 20) < 1e-12, `omega ${p.omega}`);
      check(s.settings.view === "top", `view ${s.settings.view}`);
      check(s.settings.models === "linear", `model ${s.settings.models}`);
      check(s.settings.exaggeration === 20, `sway ${s.settings.exaggeration}`);
      check(s.settings.rate_input === "period", `rate input ${s.settings.rate_input}`);
      check(!Object.values(s.settings.plots).some(Boolean), "plots open");
      check(s.link_errors.length === 0, `errors: ${s.link_errors}`);
      const search = await page.evaluate(() => location.search);
      const want = `?radius=0.6&length=0.4&period=20&gravity=9.81&mass=1&model=linear&view=top&exaggerate=20&plots=none&${expected.query}`;
      check(search === want, `address bar ${search}, expected ${want}`);
      const img = await shot(page, `${path}-4-url`);
      assertScene(sceneStats(img), "top view from the URL");
    });

    await step("invalid URL values are shown and ignored", async () => {
      await page.goto(`${base}/?length=abc&view=sideways&radius=0.6&plots=none&paused=1&${expected.query}`);
      await waitRunning(page);
      const s = await until(page, (s) => s.frames >= 2, "two frames");
      check(s.settings.params.radius === 0.6, "the valid radius was not applied");
      check(s.settings.params.length === 0.825, `length ${s.settings.params.length}`);
      check(s.settings.view === "inertial", `view ${s.settings.view}`);
      check(s.link_errors.length === 2, `link errors: ${JSON.stringify(s.link_errors)}`);
      check(/length=abc ignored/.test(s.message ?? ""), `message: ${s.message}`);
      // In the top bar, which is always in view (the sidebar keeps its scroll position).
      const shown = await find(page, (w) => /^From the link: length=abc ignored: not a number/.test(w.name ?? ""), "the link's error message");
      check(shown.w > 100 && shown.y >= 0 && shown.y + shown.h <= 40, `the message is not in the top bar: ${JSON.stringify(shown)}`);
      await shot(page, `${path}-5-invalid`);
    });

    await step('"Copy link" puts the address on the clipboard', async () => {
      const button = await find(page, (w) => w.role === "Button" && /Copy link/.test(w.name ?? ""), "Copy link button");
      await page.mouse.click(button.x + button.w / 2, button.y + button.h / 2);
      const s = await until(page, (s) => s.copied_link, "a copied link");
      const href = await page.evaluate(() => location.href);
      check(s.copied_link === href, `copied ${s.copied_link}, the page is at ${href}`);
      check(/radius=0\.6/.test(href), `the link lacks the state: ${href}`);
      const clip = await page.evaluate(() => navigator.clipboard.readText()).catch((e) => `(unreadable: ${e})`);
      check(clip === href, `clipboard holds ${clip}`);
    });

    await step("a new amplitude curve is computed a few points a frame, without stalling the page", async () => {
      await page.goto(`${base}/?preset=paper&plots=amplitude&paused=1&${expected.query}`);
      await waitRunning(page);
      await until(page, (s) => s.amplitude === "ready", "the amplitude curve", 60_000);
      // Another cable length needs another curve, computed after the first frames
      // (where the page's longest update is measured). The sidebar keeps its
      // scroll position from the steps before.
      const field = await reveal(page, async () => beside(await widgets(page), /^Cable length/, "TextInput"));
      await page.mouse.click(field.x + field.w / 2, field.y + field.h / 2);
      await page.keyboard.press("Control+A");
      await page.keyboard.type("0.6");
      await page.keyboard.press("Enter");
      const s = await until(
        page,
        (s) => s.settings.params.length === 0.6 && s.amplitude === "ready",
        "the curve for l = 0.6 m",
        60_000,
      );
      results.push(`     ${path}: longest update while the curve was computed: ${s.longest_update_ms.toFixed(1)} ms`);
      check(s.longest_update_ms < UPDATE_LIMIT_MS, `an update took ${s.longest_update_ms.toFixed(1)} ms`);
    });

    await step('"Save animation" offers the last seconds as a GIF download', async () => {
      await page.goto(`${base}/?preset=paper&plots=none&paused=1&${expected.query}`);
      await waitRunning(page);
      await until(page, (s) => s.frames >= 2, "two frames");
      // Two seconds on (shift + right arrow, one press a frame), so that the
      // animation has 2 s at 15 fps: 31 frames at 640×360.
      const box = sceneStats(await shot(page, `${path}-6-before`)).box;
      await page.mouse.click(box.x0 + 40, box.y1 - 40);
      for (let i = 0; i < 6 && (await state(page)).time < 1.99; i++) {
        const t = (await state(page)).time;
        await page.keyboard.press("Shift+ArrowRight");
        await until(page, (s) => s.time > t, `a step from t = ${t}`, 5_000);
      }
      // Export is the sidebar's last section: scroll to the bottom, open it,
      // scroll to the bottom again.
      // (A paused app draws a frame only when an event changes something:
      // a wheel at the end of the scroll range may not, so no frame is awaited.)
      const toBottom = async () => {
        await page.mouse.move(60, page.viewportSize().height / 2);
        for (let i = 0; i < 10; i++) await page.mouse.wheel(0, 600);
        await sleep(500);
        await page.mouse.move(61, page.viewportSize().height / 2 + 1);
        await sleep(500);
      };
      await toBottom();
      const header = await find(page, (w) => /^Export$/.test(w.name ?? ""), "the Export section");
      await page.mouse.click(header.x + 10, header.y + header.h / 2);
      await sleep(500);
      await toBottom();
      const button = await find(page, (w) => w.role === "Button" && /^Save animation$/.test(w.name ?? ""), "Save animation");
      const started = Date.now();
      const [download] = await Promise.all([
        page.waitForEvent("download", { timeout: 120_000 }),
        page.mouse.click(button.x + button.w / 2, button.y + button.h / 2),
      ]);
      const seconds = (Date.now() - started) / 1000;
      check(download.suggestedFilename() === "slewsway.gif", `download named ${download.suggestedFilename()}`);
      const bytes = await readFile(await download.path());
      check(bytes.subarray(0, 6).toString("latin1") === "GIF89a", "the download is not a GIF");
      const [w, h] = [bytes.readUInt16LE(6), bytes.readUInt16LE(8)];
      check(w === 640 && h === 360, `a ${w}×${h} GIF`);
      // Frames: one graphic control extension (0x21 0xF9 0x04) each.
      let frames = 0;
      for (let i = 0; i + 2 < bytes.length; i++) {
        if (bytes[i] === 0x21 && bytes[i + 1] === 0xf9 && bytes[i + 2] === 0x04) frames++;
      }
      check(frames >= 31, `${frames} frames, expected 31`);
      const s = await until(page, (s) => /^Offered slewsway.gif/.test(s.message ?? ""), "the download's message");
      results.push(`     ${path}: ${frames}-frame GIF download (${(bytes.length / 1024).toFixed(0)} kB) in ${seconds.toFixed(1)} s: ${s.message}`);
    });

    await step("no console error, page error or failed request", async () => {
      check(page.problems.length === 0, page.problems.join("\n"));
    });
  } catch {
    if (page?.problems?.length) results.push(`     ${path}: console problems:\n       ${page.problems.join("\n       ")}`);
    if (page?.logs?.length) results.push(`     ${path}: last console lines:\n       ${page.logs.slice(-15).join("\n       ")}`);
  } finally {
    await browser.close();
  }
  console.log(results.join("\n"));
}

const server = await serve(dist, 0);
const base = `http://127.0.0.1:${server.address().port}`;
if (shots) await mkdir(shots, { recursive: true });
try {
  for (const path of paths) await runPath(base, path);
} finally {
  server.close();
}
console.log(`web: ${passed} passed, ${failed} failed`);
process.exit(failed === 0 && passed > 0 ? 0 : 1);
