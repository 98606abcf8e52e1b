// The viewer in a real browser: Debian's chromium (software GL, SwiftShader) driven by
// playwright-core, against the real `jampacker serve` started here with real jobs. Checks: no
// console error, the boxes drawn equal the plan's, the step slider and the keys change what is
// drawn, the tabs, the hover label, a 10^4-box plan, and a screenshot against
// reference/carton-mixed.png (at most 1 % of pixels differ by more than 16 levels in a channel).
// Every wait is for a condition, with a deadline. Exit 0 pass, 1 fail, 77 (ctest SKIP) only when
// chromium cannot start.
//   node viewer_test.mjs            env: JAMPACKER_BIN, JAMPACKER_SOURCE_DIR, JP_WEB_TEST_MODULES
//                                   (the npm ci of tests/web), JP_WEB_TEST_OUT (artifacts)
//   JP_UPDATE_REFERENCE=1 node ...  rewrites the reference screenshot instead of comparing
import { spawn, spawnSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync, existsSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import assert from 'node:assert/strict';

const here = dirname(fileURLToPath(import.meta.url));
const binary = process.env.JAMPACKER_BIN;
const source = process.env.JAMPACKER_SOURCE_DIR || join(here, '..', '..');
const modules = resolve(process.env.JP_WEB_TEST_MODULES || join(here, 'node_modules'));
const outDir = process.env.JP_WEB_TEST_OUT || mkdtempSync(join(tmpdir(), 'jp-web-'));
const reference = join(here, 'reference', 'carton-mixed.png');
const chromiumPath = process.env.JP_CHROMIUM || '/usr/bin/chromium';
const kViewport = { width: 960, height: 640 };
const kMaxDifferentShare = 0.01;  // the bound
const kLevel = 16;

let failures = 0;
async function check(name, fn) {
  try {
    await fn();
    console.log(`ok   ${name}`);
  } catch (e) {
    failures += 1;
    console.log(`FAIL ${name}\n     ${String(e.stack || e).split('\n').join('\n     ')}`);
  }
}

// --- the server ----------------------------------------------------------------------------

// `jampacker serve` on a free port; `keyed`: SQLite with --require-keys and one orders key,
// made with `jampacker keys create` before the server starts.
function startServer({ keyed = false } = {}) {
  const dir = mkdtempSync(join(tmpdir(), 'jp-web-srv-'));
  const db = join(dir, 'jobs.db');
  let key = '';
  if (keyed) {
    const made = spawnSync(binary, ['keys', 'create', '--name', 'web', '--scope', 'orders', '--db', db], { encoding: 'utf8' });
    assert.equal(made.status, 0, made.stderr);
    key = made.stdout.trim();
  }
  const store = keyed ? ['--store', 'sqlite', '--require-keys'] : ['--store', 'memory'];
  const proc = spawn(binary, ['serve', '--host', '127.0.0.1', '--port', '0', ...store, '--workers', '2', '--db', db],
                     { stdio: ['ignore', 'ignore', 'pipe'], cwd: dir });
  const log = [];
  const listening = new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`no 'listening' within 30 s:\n${log.join('\n')}`)), 30000);
    let buf = '';
    proc.stderr.on('data', (chunk) => {
      buf += chunk;
      for (let nl; (nl = buf.indexOf('\n')) >= 0; buf = buf.slice(nl + 1)) {
        const line = buf.slice(0, nl);
        log.push(line);
        try {
          const entry = JSON.parse(line);
          if (entry.msg === 'listening') { clearTimeout(timer); resolve(entry.port); }
        } catch { /* not JSON */ }
      }
    });
    proc.on('exit', (code) => { clearTimeout(timer); reject(new Error(`server exited ${code}:\n${log.join('\n')}`)); });
  });
  return { proc, dir, log, listening, key };
}

async function postOrder(base, order, key = '') {
  const auth = key ? { Authorization: `Bearer ${key}` } : {};
  const res = await fetch(`${base}/v1/orders`, {
    method: 'POST',
    headers: { 'Content-Type': 'application/json', Prefer: 'wait=60', ...auth },
    body: JSON.stringify(order),
  });
  const doc = await res.json();
  assert.ok(res.status === 200 || res.status === 202, `POST /v1/orders: ${res.status} ${JSON.stringify(doc).slice(0, 300)}`);
  // Prefer: wait answers when the job ends or the wait is over: poll until it has ended.
  const deadline = Date.now() + 120000;
  let job = doc;
  while (job.status !== 'succeeded') {
    assert.ok(!['failed', 'canceled'].includes(job.status), `job ${job.id} ${job.status}: ${job.error}`);
    assert.ok(Date.now() < deadline, `job ${job.id} still ${job.status} after 120 s`);
    await new Promise((r) => setTimeout(r, 100));  // a poll interval, not a wait for time
    job = await (await fetch(`${base}/v1/jobs/${job.id}`, { headers: auth })).json();
  }
  return job;
}

// A 10^4-unit order: 10^4 cubes of 10 SKUs in one bin (room for 10400), then one carton that
// needs a second bin, for the tabs.
function largeOrder() {
  const items = [];
  for (let i = 0; i < 10; i += 1) items.push({ sku: `CUBE-${i}`, size: [100, 100, 100], quantity: 1000, weight: 0.5 });
  items.push({ sku: 'PALLET-WIDE', size: [2000, 2000, 300], quantity: 1, weight: 20 });
  return { order_id: 'WEB-LARGE', units: 'mm', bin: { size: [2000, 2000, 2600] }, items, options: { min_support: 0 } };
}

// --- pixels --------------------------------------------------------------------------------

// Compared in a blank page of the browser (canvas getImageData of both PNGs), so no PNG decoder
// is needed here.
async function differentShare(context, actualPng, referencePng) {
  const page = await context.newPage();
  try {
    return await comparePixels(page, actualPng, referencePng);
  } finally {
    await page.close();
  }
}

async function comparePixels(page, actualPng, referencePng) {
  return page.evaluate(async ({ a, b, level }) => {
    const load = async (b64) => createImageBitmap(await (await fetch(`data:image/png;base64,${b64}`)).blob());
    const [ia, ib] = [await load(a), await load(b)];
    if (ia.width !== ib.width || ia.height !== ib.height) return { size: `${ia.width}x${ia.height} vs ${ib.width}x${ib.height}` };
    const pixels = (img) => {
      const c = new OffscreenCanvas(img.width, img.height);
      const g = c.getContext('2d');
      g.drawImage(img, 0, 0);
      return g.getImageData(0, 0, img.width, img.height).data;
    };
    const [pa, pb] = [pixels(ia), pixels(ib)];
    let differ = 0;
    for (let i = 0; i < pa.length; i += 4) {
      if (Math.abs(pa[i] - pb[i]) > level || Math.abs(pa[i + 1] - pb[i + 1]) > level ||
          Math.abs(pa[i + 2] - pb[i + 2]) > level) differ += 1;
    }
    return { share: differ / (pa.length / 4), differ };
  }, { a: actualPng.toString('base64'), b: referencePng.toString('base64'), level: kLevel });
}

// --- the run -------------------------------------------------------------------------------

async function main() {
  assert.ok(binary, 'JAMPACKER_BIN is not set');
  mkdirSync(outDir, { recursive: true });
  const { chromium } = createRequire(join(modules, 'noop.js'))('playwright-core');

  let browser;
  try {
    browser = await chromium.launch({
      executablePath: chromiumPath,
      // Software WebGL: the same pixels on every machine, with or without a GPU.
      args: ['--use-gl=angle', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
             '--disable-gpu-rasterization', '--force-color-profile=srgb', '--font-render-hinting=none'],
      timeout: 60000,
    });
  } catch (e) {
    console.log(`SKIP: chromium cannot start (${chromiumPath}; scripts/deps.sh test installs it): ${String(e.message || e).split('\n')[0]}`);
    return 77;
  }

  const server = startServer();
  try {
    const port = await server.listening;
    const base = `http://127.0.0.1:${port}`;
    const carton = await postOrder(base, JSON.parse(readFileSync(join(source, 'examples', 'carton-mixed.json'), 'utf8')));
    const large = await postOrder(base, largeOrder());

    const context = await browser.newContext({ viewport: kViewport, deviceScaleFactor: 1 });
    const page = await context.newPage();
    const consoleErrors = [];
    page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text().slice(0, 300)); });
    page.on('pageerror', (e) => consoleErrors.push(String(e).slice(0, 300)));
    const ready = async () => {
      await page.waitForFunction(() => window.viewerState && (window.viewerState.ready || window.viewerState.error),
                                 null, { timeout: 60000 });
      return page.evaluate(() => ({ ...window.viewerState }));
    };
    const drawnIs = (n) => page.waitForFunction((want) => window.viewerState.drawn === want, n, { timeout: 30000 });

    await check('HTTP: page, bundle, caching and 404s', async () => {
      const res = await fetch(`${base}/viewer/?job=${carton.id}`);
      assert.equal(res.status, 200);
      assert.equal(res.headers.get('content-type'), 'text/html; charset=utf-8');
      assert.equal(res.headers.get('cache-control'), 'no-cache');
      const html = await res.text();
      const bundle = /src="(viewer-[0-9a-f]+\.js)"/.exec(html)?.[1];
      assert.ok(bundle, 'index.html names no bundle');
      const js = await fetch(`${base}/viewer/${bundle}`);
      assert.equal(js.status, 200);
      assert.equal(js.headers.get('content-type'), 'text/javascript; charset=utf-8');
      assert.match(js.headers.get('cache-control'), /immutable/);
      const again = await fetch(`${base}/viewer/${bundle}`, { headers: { 'If-None-Match': js.headers.get('etag') } });
      assert.equal(again.status, 304);
      const redirect = await fetch(`${base}/viewer?job=x`, { redirect: 'manual' });
      assert.equal(redirect.status, 308);
      assert.equal(redirect.headers.get('location'), '/viewer/?job=x');
      for (const path of ['/viewer/nope.js', '/viewer/..%2F..%2Fetc%2Fpasswd', '/viewer/.index.html', '/viewer/a/b']) {
        const r = await fetch(`${base}${path}`);
        assert.equal(r.status, 404, path);
        assert.equal(r.headers.get('content-type'), 'application/problem+json', path);
      }
    });

    await check('a plan: every box drawn, no console error', async () => {
      await page.goto(`${base}/viewer/?job=${carton.id}`);
      const s = await ready();
      assert.equal(s.error, null);
      const bin0 = carton.result.bins[0].placements.length;
      assert.equal(s.bins, carton.result.bins.length);
      assert.equal(s.total, bin0);
      assert.equal(s.drawn, bin0);
      assert.deepEqual(consoleErrors, []);
    });

    await check('the step slider and the arrow keys change what is drawn', async () => {
      const total = carton.result.bins[0].placements.length;
      await page.$eval('#step', (el) => { el.value = '5'; el.dispatchEvent(new Event('input', { bubbles: true })); });
      await drawnIs(5);
      await page.keyboard.press('ArrowRight');
      await drawnIs(6);
      await page.keyboard.press('ArrowLeft');
      await page.keyboard.press('ArrowLeft');
      await drawnIs(4);
      assert.equal(await page.textContent('#stepLabel'), `4 / ${total}`);
      await page.keyboard.press('End');  // not bound: nothing changes
      await page.$eval('#step', (el) => { el.value = el.max; el.dispatchEvent(new Event('input', { bubbles: true })); });
      await drawnIs(total);
    });

    await check('play runs the steps to the end', async () => {
      const total = carton.result.bins[0].placements.length;
      await page.keyboard.press('Space');
      await page.waitForFunction(() => window.viewerState.playing, null, { timeout: 10000 });
      await page.waitForFunction((t) => !window.viewerState.playing && window.viewerState.drawn === t, total, { timeout: 60000 });
    });

    await check('hovering a box shows its label', async () => {
      // The last box placed is on top: under its centre the pointer finds it or one beside it.
      const last = carton.result.bins[0].placements.length - 1;
      const p = await page.evaluate((i) => window.viewerState.screenOf(i), last);
      await page.mouse.move(p.x, p.y);
      await page.waitForFunction(() => getComputedStyle(document.getElementById('tip')).display === 'block', null, { timeout: 10000 });
      const text = await page.textContent('#tip');
      const hovered = await page.evaluate(() => window.viewerState.hovered);
      const box = carton.result.bins[0].placements.slice().sort((a, b) => a.sequence - b.sequence)[hovered];
      assert.ok(box, `hovered ${hovered}`);
      for (const [key, value] of [['sku', box.sku], ['unit', box.unit], ['sequence', box.sequence]]) {
        assert.match(text, new RegExp(`${key} +${value}\\b`), text);
      }
      assert.match(text, /com_margin +[0-9.]+ mm/);
      await page.mouse.move(2, kViewport.height - 2);
    });

    await check('screenshot matches reference/carton-mixed.png', async () => {
      await page.selectOption('#colour', 'sku');
      await page.waitForFunction(() => getComputedStyle(document.getElementById('tip')).display === 'none', null, { timeout: 10000 });
      await page.waitForFunction(() => !window.viewerState.pending, null, { timeout: 10000 });
      const shot = await page.locator('#stage').screenshot({ animations: 'disabled' });
      writeFileSync(join(outDir, 'carton-mixed.actual.png'), shot);
      if (process.env.JP_UPDATE_REFERENCE === '1') {
        mkdirSync(dirname(reference), { recursive: true });
        writeFileSync(reference, shot);
        console.log(`     wrote ${reference}`);
        return;
      }
      assert.ok(existsSync(reference), `no ${reference}: run with JP_UPDATE_REFERENCE=1 to make it`);
      const d = await differentShare(context, shot, readFileSync(reference));
      assert.ok(d.size === undefined, `screenshot size differs: ${d.size}`);
      console.log(`     ${d.differ} pixels (${(100 * d.share).toFixed(3)} %) differ by more than ${kLevel} levels`);
      assert.ok(d.share <= kMaxDifferentShare, `see ${join(outDir, 'carton-mixed.actual.png')}`);
    });

    await check('colour by support and CoM margin', async () => {
      for (const mode of ['support', 'com_margin', 'sku']) {
        await page.selectOption('#colour', mode);
        await page.waitForFunction((m) => window.viewerState.colour === m, mode, { timeout: 10000 });
      }
      assert.deepEqual(consoleErrors, []);
    });

    await check('a 10^4-box bin: drawn whole, tabs switch', async () => {
      const bins = large.result.bins;
      assert.ok(bins.length >= 2, `the large order took ${bins.length} bin(s)`);
      assert.ok(bins[0].placements.length >= 9000, `bin 0 has ${bins[0].placements.length} boxes`);
      const loadStart = Date.now();
      await page.goto(`${base}/viewer/?job=${large.id}`);
      const s = await ready();
      const loadMs = Date.now() - loadStart;
      assert.equal(s.error, null);
      assert.equal(s.drawn, bins[0].placements.length);
      // Figures for docs/benchmarks.md (not asserted: software GL on a shared machine).
      const frameMs = await page.evaluate(() => window.viewerState.measureFrames(6));
      console.log(`     a bin of ${bins[0].placements.length} boxes: page ready in ${loadMs} ms, ` +
                  `${frameMs.toFixed(1)} ms a frame while turning`);
      // The slider moves through all of it.
      await page.$eval('#step', (el) => { el.value = '10'; el.dispatchEvent(new Event('input', { bubbles: true })); });
      await drawnIs(10);
      const last = bins.length - 1;
      await page.click(`#tabs button[data-bin="${last}"]`);
      await page.waitForFunction((k) => window.viewerState.bin === k, last, { timeout: 30000 });
      await drawnIs(bins[last].placements.length);
      const placed = bins.reduce((n, b) => n + b.placements.length, 0);
      assert.equal(placed, 10001);
      assert.deepEqual(consoleErrors, []);
    });

    await check('an execution: the arm plays the trajectory, boxes appear as placed', async () => {
      const res = await fetch(`${base}/v1/jobs/${carton.id}/executions`, {
        method: 'POST', headers: { 'Content-Type': 'application/json' },
        body: JSON.stringify({ cell: 'kr120r2500pro', mode: 'simulate', options: { seed: 7 } }),
      });
      const exec = await res.json();
      assert.equal(res.status, 202, JSON.stringify(exec));
      // The events the page reads, read here too: the first box's command, and when placed.
      const text = await (await fetch(`${base}/v1/executions/${exec.id}/trajectory`)).text();
      const events = text.split('\n').filter((l) => l.trim()).map((l) => JSON.parse(l));
      const placeEnd = events.find((e) => e.type === 'segment' && e.step === 0 && e.segment.stage === 'place');
      const command = events.find((e) => e.type === 'attempt' && e.step === 0).command;
      assert.ok(placeEnd, 'no place segment for step 0');
      consoleErrors.length = 0;
      await page.goto(`${base}/viewer/?execution=${exec.id}`);
      const s = await ready();
      assert.equal(s.error, null);
      assert.equal(s.mode, 'execution');
      const total = carton.result.bins[0].placements.length;
      assert.equal(s.drawn, total);  // at the end, every box placed
      // At the end of the first place motion the cup face is on the first box's top face, at
      // the commanded spot: the page's forward kinematics agree with the executor's.
      const endMs = Math.round(1000 * (placeEnd.segment.start_time + placeEnd.segment.duration));
      await page.$eval('#step', (el, v) => { el.value = String(v); el.dispatchEvent(new Event('input', { bubbles: true })); }, endMs);
      await page.waitForFunction((ms) => Math.round(window.viewerState.time * 1000) === ms, endMs, { timeout: 10000 });
      const tool = await page.evaluate(() => window.viewerState.tool);
      const cell = await (await fetch(`${base}/viewer/cell-kr120r2500pro.json`)).json();
      const box = carton.result.bins[0].placements.find((p) => p.sequence === 0);
      const top = [command.x, command.y, command.z + box.size[2] / 1000];
      const yaw = cell.bin.rpy_deg[2] * Math.PI / 180;  // the reference bin is only turned about z
      const want = [cell.bin.position[0] + Math.cos(yaw) * top[0] - Math.sin(yaw) * top[1],
                    cell.bin.position[1] + Math.sin(yaw) * top[0] + Math.cos(yaw) * top[1],
                    cell.bin.position[2] + top[2]];
      const off = Math.hypot(...tool.map((v, i) => v - want[i]));
      assert.ok(off < 0.005, `tool at ${tool}, the box top at ${want}: ${off} m apart`);
      await page.locator('#stage').screenshot({ path: join(outDir, 'execution.actual.png') });  // to look at
      // Opened as a job, an execution says what to open instead.
      await page.goto(`${base}/viewer/?job=${exec.id}`);
      assert.match((await ready()).error, /is an execution: open \/viewer\/\?execution=/);
      await page.goto(`${base}/viewer/?execution=${exec.id}`);
      await ready();
      // Time 0: nothing placed yet.
      await page.$eval('#step', (el) => { el.value = '0'; el.dispatchEvent(new Event('input', { bubbles: true })); });
      await drawnIs(0);
      await page.keyboard.press('ArrowRight');  // to the first placement (and those made by hand then)
      const first = await page.evaluate(() => window.viewerState.placedTimes[0]);
      await page.waitForFunction((t) => window.viewerState.time === t && window.viewerState.drawn > 0, first, { timeout: 10000 });
      assert.deepEqual(consoleErrors, []);
    });

    await check('an unknown job: the page says so', async () => {
      await page.goto(`${base}/viewer/?job=jnosuchjob`);
      const s = await ready();
      assert.match(s.error, /404/);
    });

    await check('--require-keys: the page is open, the plan needs #key=', async () => {
      const keyed = startServer({ keyed: true });
      try {
        const keyedBase = `http://127.0.0.1:${await keyed.listening}`;
        const job = await postOrder(keyedBase, JSON.parse(readFileSync(join(source, 'examples', 'carton-mixed.json'), 'utf8')), keyed.key);
        await page.goto(`${keyedBase}/viewer/?job=${job.id}#key=${keyed.key}`);
        const s = await ready();
        assert.equal(s.error, null);
        assert.equal(s.drawn, job.result.bins[0].placements.length);
        await page.goto(`${keyedBase}/viewer/?job=${job.id}`);  // no key: the page loads, the plan is refused
        assert.match((await ready()).error, /401/);
      } finally {
        keyed.proc.kill('SIGTERM');
        rmSync(keyed.dir, { recursive: true, force: true });
      }
    });
  } finally {
    await browser.close();
    server.proc.kill('SIGTERM');
    rmSync(server.dir, { recursive: true, force: true });
  }
  console.log(`viewer_test: ${failures === 0 ? 'all checks passed' : failures + ' check(s) failed'}`);
  return failures === 0 ? 0 : 1;
}

main().then((code) => process.exit(code), (e) => { console.log(`FAIL ${e.stack || e}`); process.exit(1); });
