// Browser test of the sslrl viewer: starts `sslrl serve` on a free port, drives Debian's
// chromium headless through playwright-core, and checks what issue 5 asks for: the page
// loads with no console errors, the field is drawn, live frames arrive and move, play starts
// an episode that ends with a goal shown, a recorded episode replays to its end, a
// screenshot is saved and is not blank. The server is always killed.
//
// usage: node viewer_test.mjs SSLRL_BINARY OUT_DIR
import { spawn, execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, mkdirSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const [sslrl, outDir = join(here, 'out')] = process.argv.slice(2);
if (!sslrl || !existsSync(sslrl)) {
  console.error('usage: node viewer_test.mjs SSLRL_BINARY [OUT_DIR]');
  process.exit(2);
}
const CHROMIUM = process.env.SSLRL_CHROMIUM || '/usr/bin/chromium';
const started = Date.now();
let server = null;
let browser = null;
const userDataDir = mkdtempSync(join(tmpdir(), 'sslrl-chromium-'));
const work = mkdtempSync(join(tmpdir(), 'sslrl-viewer-test-'));

function cleanup() {
  if (server && server.exitCode === null) server.kill('SIGKILL');
  rmSync(userDataDir, { recursive: true, force: true });
  rmSync(work, { recursive: true, force: true });
}
process.on('exit', cleanup);
// The whole test is bounded: a hang anywhere fails it instead of blocking CI.
const watchdog = setTimeout(() => { console.error('FAIL: timed out after 110 s'); process.exit(1); }, 110_000);

let passed = 0, failed = 0;
function check(name, ok, detail = '') {
  if (ok) { passed++; console.log(`ok   ${name}`); }
  else { failed++; console.log(`FAIL ${name}${detail ? ': ' + detail : ''}`); }
}

// playwright-core from the committed package-lock.json; installed here if missing.
if (!existsSync(join(here, 'node_modules', 'playwright-core'))) {
  console.log('installing playwright-core (npm ci)');
  execFileSync('npm', ['ci', '--no-audit', '--no-fund'], { cwd: here, stdio: 'inherit' });
}
const { chromium } = await import('playwright-core');

async function startServer(args) {
  server = spawn(sslrl, ['serve', '--port', '0', ...args], { stdio: ['ignore', 'pipe', 'inherit'] });
  return new Promise((resolve, reject) => {
    let out = '';
    const timer = setTimeout(() => reject(new Error('sslrl serve printed no URL in 10 s')), 10_000);
    server.stdout.on('data', (chunk) => {
      out += chunk;
      const m = out.match(/http:\/\/[^\s]+\//);
      if (m) { clearTimeout(timer); resolve(m[0]); }
    });
    server.on('exit', (code) => reject(new Error(`sslrl serve exited with ${code}`)));
  });
}

try {
  mkdirSync(outDir, { recursive: true });
  // A recording to replay: three hand-coded test episodes.
  const records = join(work, 'records');
  execFileSync(sslrl, ['eval', '--policy', 'handcoded', '--episodes', '3', '--threads', '1', '--record', records]);
  // A run directory for the dashboard: a short real training with evaluations every 100
  // episodes (Experiment 1's config, smaller numbers).
  const config = join(work, 'exp1_short.toml');
  const text = readFileSync(join(here, '..', '..', 'experiments', 'exp1_stationary_ball.toml'), 'utf8')
    .replace(/^test_episodes = \d+/m, 'test_episodes = 40')
    .replace(/^during_training = \d+/m, 'during_training = 40')
    .replace(/^every = \d+/m, 'every = 100');
  writeFileSync(config, text);
  const run = join(work, 'run');
  execFileSync(sslrl, ['train', config, '--episodes', '300', '--threads', '1', '--quiet', '--no-baseline', '--out', run]);
  const url = await startServer(['--records', records, '--run', run]);
  console.log(`server at ${url}`);

  // A fresh profile each run (playwright passes it to chromium as --user-data-dir).
  browser = await chromium.launchPersistentContext(userDataDir, {
    executablePath: CHROMIUM,
    headless: true,
    viewport: { width: 1320, height: 820 },
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  const page = browser.pages()[0] || await browser.newPage();
  const consoleErrors = [];
  page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  page.on('pageerror', (e) => consoleErrors.push(String(e)));
  // Nothing but the viewer's own server may be asked for anything.
  const foreign = [];
  page.on('request', (r) => { if (!r.url().startsWith(url) && !r.url().startsWith('data:')) foreign.push(r.url()); });

  await page.goto(url, { waitUntil: 'load' });
  await page.waitForFunction(() => window.sslrl && window.sslrl.live.frames > 2, null, { timeout: 10_000 });

  // The field is drawn: carpet green and white line pixels on the live canvas.
  const pixels = await page.evaluate(() => {
    const c = document.getElementById('live-canvas');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let green = 0, white = 0, blue = 0;
    for (let i = 0; i < d.length; i += 4) {
      const [r, g, b] = [d[i], d[i + 1], d[i + 2]];
      if (r === 31 && g === 107 && b === 52) green++;
      if (r > 240 && g > 240 && b > 240) white++;
      if (r < 80 && g > 90 && g < 130 && b > 230) blue++;
    }
    return { green, white, blue, total: d.length / 4 };
  });
  check('field is drawn (carpet and lines)', pixels.green > pixels.total * 0.3 && pixels.white > 500,
    JSON.stringify(pixels));
  check('a blue robot is drawn', pixels.blue > 50, JSON.stringify(pixels));

  // Live frames arrive and the robot moves between two reads.
  const first = await page.evaluate(() => ({ n: window.sslrl.live.frames, f: window.sslrl.live.last }));
  await page.waitForTimeout(600);
  const second = await page.evaluate(() => ({ n: window.sslrl.live.frames, f: window.sslrl.live.last }));
  check('live frames arrive', second.n - first.n >= 15, `${second.n - first.n} frames in 0.6 s`);
  // The end of an episode is held on screen for 1 s (the same frame repeats), so a later
  // read is waited for, up to 5 s.
  const moved = await page.waitForFunction((r) => JSON.stringify(window.sslrl.live.last.r) !== r,
    JSON.stringify(first.f.r), { timeout: 5_000 }).then(() => true, () => false);
  check('positions change between two reads', moved);

  // Pause, reset (the episode's start), then play: the episode ends with a goal shown.
  if ((await page.textContent('#play')) === 'Pause') await page.click('#play');
  await page.waitForFunction(() => document.getElementById('play').textContent === 'Play');
  await page.click('#reset');
  await page.waitForTimeout(200);
  const ep = await page.evaluate(() => window.sslrl.live.last.ep);
  const paused = await page.evaluate(() => window.sslrl.live.last.s);
  check('reset shows the start of the episode', paused === 0, `step ${paused}`);
  await page.click('#play');
  await page.waitForFunction((e) => window.sslrl.live.events.some((x) => x.ep === e && x.type === 'goal'), ep,
    { timeout: 20_000 });
  await page.waitForFunction(() => document.getElementById('live-outcome').textContent === 'GOAL', null,
    { timeout: 5_000 });
  const goalItems = await page.$$eval('#live-events li.goal', (li) => li.map((x) => x.textContent));
  check('play: the episode ends with a goal event shown', goalItems.some((t) => t.includes(`ep ${ep} `) && t.includes('GOAL')),
    JSON.stringify(goalItems.slice(0, 3)));
  await page.screenshot({ path: join(outDir, 'viewer-live.png') });

  // Dragging the ball places it: the next frame has the ball where it was dropped.
  await page.click('#play');  // pause
  await page.waitForFunction(() => document.getElementById('play').textContent === 'Play');
  await page.click('#reset');
  await page.waitForTimeout(200);
  // Drag the ball to (-1.5, 0.5): no robot can be there (the agent starts within 1.2 m of a
  // ball at x >= 0.5).
  const box = await page.locator('#live-canvas').boundingBox();
  const drag = await page.evaluate(() => {
    const f = window.sslrlField, c = document.getElementById('live-canvas'), b = window.sslrl.live.last.b;
    return { from: [f.px(b[0]), f.py(b[1])], to: [f.px(-1.5), f.py(0.5)], size: [c.width, c.height] };
  });
  const sx = box.width / drag.size[0], sy = box.height / drag.size[1];
  await page.mouse.move(box.x + drag.from[0] * sx, box.y + drag.from[1] * sy);
  await page.mouse.down();
  await page.mouse.move(box.x + drag.to[0] * sx, box.y + drag.to[1] * sy, { steps: 5 });
  await page.mouse.up();
  const placed = await page.waitForFunction(() => {
    const b = window.sslrl.live.last.b;
    return Math.abs(b[0] + 1.5) < 0.02 && Math.abs(b[1] - 0.5) < 0.02;
  }, null, { timeout: 5_000 }).then(() => true, () => false);
  check('dragging the ball places it', placed, JSON.stringify(await page.evaluate(() => window.sslrl.live.last.b)));

  // Replay of a recorded episode plays to its end, the goal marked on the timeline.
  await page.click('#tab-replay');
  await page.waitForFunction(() => window.sslrl.replay.recording !== null, null, { timeout: 5_000 });
  await page.selectOption('#replay-speed', '4');
  await page.click('#replay-play');
  await page.waitForFunction(() => document.getElementById('replay-state').dataset.ended === '1', null,
    { timeout: 15_000 });
  const endText = await page.textContent('#replay-state');
  check('replay plays to its end', endText.startsWith('ended: goal'), endText);
  const marks = await page.evaluate(() => {
    const c = document.getElementById('markers');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let goal = 0, kick = 0;
    for (let i = 0; i < d.length; i += 4) {
      if (d[i] === 95 && d[i + 1] === 211 && d[i + 2] === 95) goal++;
      if (d[i] === 255 && d[i + 1] === 179 && d[i + 2] === 71) kick++;
    }
    return { goal, kick };
  });
  check('kick and goal are marked on the timeline', marks.goal > 0 && marks.kick > 0, JSON.stringify(marks));
  const shot = join(outDir, 'viewer-replay.png');
  await page.screenshot({ path: shot });
  const variance = await page.evaluate(() => {
    const c = document.getElementById('replay-canvas');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let sum = 0, sum2 = 0, n = 0;
    for (let i = 0; i < d.length; i += 4) { const v = (d[i] + d[i + 1] + d[i + 2]) / 3; sum += v; sum2 += v * v; n++; }
    return sum2 / n - (sum / n) ** 2;
  });
  const size = statSync(shot).size;
  check('screenshot saved and not blank', size > 20_000 && variance > 100, `${size} bytes, canvas variance ${variance.toFixed(0)}`);

  // The dashboard: the learning curve has the run's evaluations, the heat map its cells.
  await page.click('#tab-training');
  const dash = await page.waitForFunction(() => window.sslrl.training.metricsRows >= 3 && window.sslrl.training.valueMapCells > 1000,
    null, { timeout: 10_000 }).then(() => true, () => false);
  check('dashboard shows the learning curve and the V(s) map', dash,
    JSON.stringify(await page.evaluate(() => window.sslrl.training)));
  const heat = await page.evaluate(() => {
    const c = document.getElementById('vmap');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    const colours = new Set();
    for (let i = 0; i < d.length; i += 16) colours.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
    return colours.size;
  });
  check('the heat map has many shades', heat > 50, `${heat} colours`);
  await page.screenshot({ path: join(outDir, 'viewer-training.png') });

  // The run's model plays live as the "learned" policy.
  await page.click('#tab-live');
  await page.selectOption('#policy', 'learned');
  await page.click('#play');  // it was paused above
  const learned = await page.waitForFunction(() => window.sslrl.live.frames > 0 &&
    document.getElementById('policy').value === 'learned' && document.getElementById('play').textContent === 'Pause',
  null, { timeout: 5_000 }).then(() => true, () => false);
  const l0 = await page.evaluate(() => window.sslrl.live.last);
  await page.waitForTimeout(500);
  const l1 = await page.evaluate(() => window.sslrl.live.last);
  check('the learned policy plays live', learned && (l0.s !== l1.s || l0.ep !== l1.ep), JSON.stringify([l0.s, l1.s]));
  check('no console errors', consoleErrors.length === 0, consoleErrors.join(' | '));
  check('no request leaves the viewer', foreign.length === 0, foreign.join(' '));
  // Every page is gone now: the server must still answer (vanished clients are dropped,
  // not fatal), then stop cleanly on SIGTERM.
  await browser.close();
  browser = null;
  await new Promise((r) => setTimeout(r, 1500));
  const alive = server.exitCode === null && (await fetch(url + 'api/live/status').then((r) => r.ok, () => false));
  check('the server outlives its clients', alive);
  server.kill('SIGTERM');
  const code = await new Promise((r) => { const t = setTimeout(() => r('timeout'), 5000); server.once('exit', (c) => { clearTimeout(t); r(c); }); });
  check('the server stops cleanly on SIGTERM', code === 0, `exit ${code}`);
} catch (e) {
  check('test ran to its end', false, e.stack || String(e));
} finally {
  if (browser) await browser.close().catch(() => {});
  if (server && server.exitCode === null) {
    server.kill('SIGTERM');
    await new Promise((r) => { const t = setTimeout(r, 3000); server.once('exit', () => { clearTimeout(t); r(); }); });
  }
  clearTimeout(watchdog);
}
console.log(`viewer: ${passed} passed, ${failed} failed in ${((Date.now() - started) / 1000).toFixed(1)} s`);
process.exit(failed === 0 && passed > 0 ? 0 : 1);
