// End-to-end test of the browser view (docs/VIEWER.md) in Debian's headless Chromium, driven by
// puppeteer-core: a real-time walk-server of the small robot, walk-viewer in front of it, and
// pages that load, draw the robot where its pelvis state says, walk to a clicked point (the
// state over DDS, read by walk-cli, confirms), drag a block onto the path (the server re-plans),
// and a page without the token that cannot command; the server's plan drawn as the footsteps
// ahead, the commanded-vs-measured joint charts, a block added by another DDS client (walk-cli)
// shown. Then the recording is replayed, and a walk-sim scenario report (--sim) is replayed.
// Screenshots: <out>/*.png. Usage (ctest viewer_e2e_chromium):
//   node web/test/e2e.mjs --server build/server/walk-server --viewer build/clients/walk_viewer/walk-viewer \
//        --cli build/clients/walk_cli/walk-cli --sim build/clients/walk_sim/walk-sim --out build/viewer-e2e
import { spawn, execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import puppeteer from 'puppeteer-core';
import { PNG } from 'pngjs';

const arg = (name, fallback) => {
  const i = process.argv.indexOf(`--${name}`);
  return i > 0 ? process.argv[i + 1] : fallback;
};
const serverBin = arg('server'), viewerBin = arg('viewer'), cliBin = arg('cli'), simBin = arg('sim');
const repoRoot = path.resolve(path.dirname(new URL(import.meta.url).pathname), '../..');
const out = arg('out', 'viewer-e2e');
const chromium = arg('chromium', '/usr/bin/chromium');
// --model URDF --draw-only: another robot (JVRC-1), only loaded and drawn (step 1); exit 77
// (skipped) when its URDF is absent.
const model = arg('model', 'small');
const drawOnly = process.argv.includes('--draw-only');
if (model !== 'small' && !fs.existsSync(model)) {
  console.log(`e2e: skipped: no robot at ${model} (tests read the shared robots from <repo root>/../shared/robots)`);
  process.exit(77);
}
fs.mkdirSync(out, { recursive: true });
if (!fs.existsSync(chromium)) {
  console.error(`e2e: no Chromium at ${chromium} (Debian's package 'chromium'; bash setup.sh installs it)`);
  process.exit(1);
}
const domain = String(1 + (process.pid % 200));
const robotNs = `viewer_${process.pid}`;
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const children = [];
let passed = 0, failed = 0;
const t0 = Date.now();
function check(ok, what) {
  what = `[${((Date.now() - t0) / 1000).toFixed(1)} s] ${what}`;
  if (ok) { passed++; console.log(`ok   ${what}`); } else { failed++; console.log(`FAIL ${what}`); }
  return ok;
}
function start(bin, args, name) {
  const p = spawn(bin, args, { stdio: ['ignore', 'pipe', 'pipe'] });
  const logFile = fs.createWriteStream(path.join(out, `${name}.log`));
  p.stdout.pipe(logFile);
  p.stderr.pipe(logFile);
  children.push(p);
  return p;
}
async function waitFor(what, f, timeoutMs, stepMs = 100) {
  const end = Date.now() + timeoutMs;
  for (;;) {
    const v = await f();
    if (v) return v;
    if (Date.now() > end) throw new Error(`timed out after ${timeoutMs / 1000} s waiting for ${what}`);
    await sleep(stepMs);
  }
}
// The state over DDS from another client (walk-cli status): pelvis and mode.
function ddsStatus() {
  const text = execFileSync(cliBin, ['--robot', robotNs, '--domain', domain, '--timeout', '10', 'status'], { encoding: 'utf8' });
  const m = text.match(/\|\s*(\w+)\s*\|.*pelvis \(([-\d.]+), ([-\d.]+), ([-\d.]+)\)/);
  if (!m) throw new Error(`walk-cli status: no pelvis in ${JSON.stringify(text)}`);
  return { mode: m[1], pelvis: [Number(m[2]), Number(m[3]), Number(m[4])] };
}
function decode(file) { return PNG.sync.read(fs.readFileSync(file)); }
// Pixels that differ between two screenshots (robot shown / hidden): their bounding box and count.
function diffBox(a, b, r) {
  let n = 0, x0 = Infinity, y0 = Infinity, x1 = -1, y1 = -1;
  for (let y = Math.max(0, r.top); y < Math.min(a.height, r.bottom); ++y) for (let x = Math.max(0, r.left); x < Math.min(a.width, r.right); ++x) {
    const i = 4 * (y * a.width + x);
    const d = Math.abs(a.data[i] - b.data[i]) + Math.abs(a.data[i + 1] - b.data[i + 1]) + Math.abs(a.data[i + 2] - b.data[i + 2]);
    if (d > 30) { n++; x0 = Math.min(x0, x); y0 = Math.min(y0, y); x1 = Math.max(x1, x); y1 = Math.max(y1, y); }
  }
  return { n, x0, y0, x1, y1 };
}
function differsNear(a, b, px, py, r) {
  let n = 0;
  for (let y = Math.max(0, Math.round(py - r)); y <= Math.min(a.height - 1, Math.round(py + r)); ++y)
    for (let x = Math.max(0, Math.round(px - r)); x <= Math.min(a.width - 1, Math.round(px + r)); ++x) {
      const i = 4 * (y * a.width + x);
      if (Math.abs(a.data[i] - b.data[i]) + Math.abs(a.data[i + 1] - b.data[i + 1]) + Math.abs(a.data[i + 2] - b.data[i + 2]) > 30) n++;
    }
  return n;
}
async function startViewer(extra, name) {
  const urlFile = path.join(out, `${name}.url`);
  fs.rmSync(urlFile, { force: true });
  const p = start(viewerBin, ['--robot', robotNs, '--domain', domain, '--listen', '127.0.0.1:0', '--url-file', urlFile, ...extra], name);
  const url = await waitFor(`${name} address`, () => fs.existsSync(urlFile) && fs.readFileSync(urlFile, 'utf8').trim(), 30000);
  return { p, url };
}
async function openPage(browser, url) {
  const page = await browser.newPage();
  await page.setViewport({ width: 1000, height: 640 });
  page.on('pageerror', (e) => console.log(`page error: ${e.message}`));
  page.on('error', (e) => console.log(`page crashed: ${e.message}`));
  // fps=5: the software-rendered page draws 5 times a second, so its input stays responsive on a
  // loaded machine (the state still arrives at every message).
  await page.goto(url + (url.includes('?') ? '&' : '?') + 'fps=5', { waitUntil: 'load' });
  return page;
}
const stats = (page) => page.evaluate(() => ({
  states: window.viewer.stats.states,
  replies: window.viewer.stats.replies,
  walking: window.viewer.stats.walking.map((w) => ({ plan: w.plan, status: w.status, detail: w.detail })),
  robotLoaded: window.viewer.robotLoaded,
  terrain: window.viewer.terrain(),
  plan: window.viewer.plan().msg,
  planDrawn: window.viewer.plan().drawn,
  steps: window.viewer.stats.stepsMsg ? window.viewer.stats.stepsMsg.steps : [],
}));
// walk-cli as another DDS client (not the page's gateway).
function cli(args) {
  return execFileSync(cliBin, ['--robot', robotNs, '--domain', domain, '--timeout', '10', ...args], { encoding: 'utf8' });
}
async function screen(page, p) {
  const r = await page.evaluate((p) => {
    const s = window.viewer.worldToScreen(p);
    const canvas = document.querySelector('#view canvas');
    const c = canvas.getBoundingClientRect();
    const inCanvas = s.inside && s.x > c.left && s.x < c.right && s.y > c.top && s.y < c.bottom;
    // What a click there would reach: the canvas, or an element drawn over it (a panel, the banner).
    const top = inCanvas ? document.elementFromPoint(s.x, s.y) : null;
    const over = top && top !== canvas ? (top.id || top.tagName.toLowerCase()) : '';
    return { ...s, inCanvas, over };
  }, p);
  if (!r.inCanvas) throw new Error(`the point (${p}) is outside the 3D view (${r.x.toFixed(0)}, ${r.y.toFixed(0)})`);
  return r;
}
// The screen position of a world point that is to be clicked: the 3D view must be what is under it.
async function clickPoint(page, p) {
  const r = await screen(page, p);
  if (r.over) throw new Error(`the point (${p}) at (${r.x.toFixed(0)}, ${r.y.toFixed(0)}) is covered by the page's "${r.over}": a click there would not reach the 3D view`);
  return r;
}
async function replyTo(page, op, from, timeout_ms = 150000) {
  return waitFor(`the reply to ${op}`, async () => {
    const r = (await stats(page)).replies.slice(from).find((x) => x.op === op);
    return r || null;
  }, timeout_ms);
}

let browser;
try {
  // The scenario report to replay (step 7): walk-sim runs the small robot's stairs meanwhile.
  let simDone = null;
  if (simBin && !drawOnly) {
    const sim = start(simBin, ['run', path.join(repoRoot, 'scenarios/small_stairs.yaml'), '--out', path.join(out, 'report'), '--no-plots',
      '--trajectory-hz', '20'], 'walk-sim');
    simDone = new Promise((resolve) => sim.on('exit', (code) => resolve(code)));
  }
  start(serverBin, ['--robot', robotNs, '--domain', domain, '--model', model, '--clock', 'realtime'], 'walk-server');
  // 20 states/s to the page: a software-rendered (swiftshader) page on a loaded machine keeps up;
  // the 60 Hz stream is measured by the gateway benchmark (docs/PERFORMANCE.md).
  const viewer = await startViewer(['--model', model, '--state-hz', '20', '--record', path.join(out, 'walk.jsonl')], 'walk-viewer');
  const tokenUrl = viewer.url;
  const plainUrl = tokenUrl.replace(/\?token=.*$/, '');
  browser = await puppeteer.launch({
    executablePath: chromium, headless: true, protocolTimeout: 600000,
    args: ['--no-sandbox', '--use-gl=swiftshader', '--enable-unsafe-swiftshader'],
  });

  // 1. The page loads, the robot is drawn where its pelvis state says.
  const page = await openPage(browser, tokenUrl);
  await waitFor('the robot and the state in the page', async () => { const s = await stats(page); return s.robotLoaded && s.states > 10; }, 60000);
  check(true, 'the page loads, the URDF and meshes load, the state streams');
  // The camera scaled to the robot's leg (the small robot's is 0.205 m).
  const k = await page.evaluate(() => window.viewer.hello().leg_length_m / 0.205);
  const p0 = await page.evaluate(() => window.viewer.state().pelvis.p);
  await page.evaluate((k, c) => window.viewer.lookAt([c[0] + 0.1 * k, c[1], 0.5 * c[2]], [c[0] - 0.6 * k, c[1] - 1.0 * k, 0.6 * k]), k, p0);
  await sleep(300);
  const pelvis = await page.evaluate(() => window.viewer.state().pelvis.p);
  const shown = path.join(out, 'robot.png'), hidden = path.join(out, 'robot_hidden.png');
  const canvas = await page.evaluate(() => { const r = document.querySelector('#view canvas').getBoundingClientRect(); return { left: Math.round(r.left), top: Math.round(r.top), right: Math.round(r.right), bottom: Math.round(r.bottom) }; });
  // Each screenshot after two animation frames, so that the frame drawn with (without) the robot
  // is the one presented: on a loaded machine (CI: two ctest jobs beside the software renderer) a
  // screenshot once caught the frame before the change and both images were the same. Taken
  // again (at most 3 times) while no pixel differs at all.
  const frames = () => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  let box = { n: 0 };
  for (let attempt = 0; attempt < 3 && box.n === 0; ++attempt) {
    await page.evaluate(() => window.viewer.setOverlaysVisible(false));
    await frames();
    await page.screenshot({ path: shown });
    await page.evaluate(() => window.viewer.setRobotVisible(false));
    await frames();
    await page.screenshot({ path: hidden });
    await page.evaluate(() => { window.viewer.setRobotVisible(true); window.viewer.setOverlaysVisible(true); });
    box = diffBox(decode(shown), decode(hidden), canvas);
    if (box.n === 0) console.log(`info robot pixels: the two screenshots were the same (attempt ${attempt + 1})`);
  }
  const pp = await screen(page, pelvis);
  const near = differsNear(decode(shown), decode(hidden), pp.x, pp.y, 6);
  check(box.n > 2000 && pp.x >= box.x0 && pp.x <= box.x1 && pp.y >= box.y0 && pp.y <= box.y1 && near > 20,
    `the robot's pixels (${box.n}, box x ${box.x0}..${box.x1}, y ${box.y0}..${box.y1}) are where its pelvis ` +
    `(${pelvis.map((v) => v.toFixed(3))}) projects (${pp.x.toFixed(0)}, ${pp.y.toFixed(0)}; ${near} robot pixels within 6 px)`);

  if (drawOnly) throw new Error('draw only');
  // 2. A click on the ground sends a route; the robot walks there (the state over DDS confirms).
  const goal = [0.3, 0.1];
  let from = (await stats(page)).replies.length;
  let p = await clickPoint(page, [goal[0], goal[1], 0]);
  await page.mouse.click(p.x, p.y);
  const routeReply = await replyTo(page, 'route', from);
  check(routeReply.accepted, `a click on the ground at (${goal}) sends a route: ${routeReply.accepted ? 'accepted' : routeReply.reason}`);
  // The server's plan (topic plan) reaches the page and its footsteps are drawn: the pixels that
  // differ with the plan shown / hidden (robot, overlays and terrain hidden) at each planned sole
  // (the ones ahead blue, the landed ones grey: both drawn).
  const planned = await waitFor('the plan in the page', async () => {
    const s = await stats(page);
    return s.plan && s.plan.kind === 'route' && s.plan.footsteps.length >= 4 ? s.plan : null;
  }, 30000, 50);
  const tPlan = await page.evaluate(() => window.viewer.state().t);
  await page.evaluate(() => { window.viewer.setRobotVisible(false); window.viewer.setOverlaysVisible(false); window.viewer.setPlanVisible(true); });
  const planShot = path.join(out, 'plan.png'), planHidden = path.join(out, 'plan_hidden.png');
  await page.screenshot({ path: planShot });
  await page.evaluate(() => window.viewer.setPlanVisible(false));
  await page.screenshot({ path: planHidden });
  await page.evaluate(() => { window.viewer.setRobotVisible(true); window.viewer.setOverlaysVisible(true); });
  const shotA = decode(planShot), shotB = decode(planHidden);
  let seen = 0;
  for (const f of planned.footsteps) {
    const c = await screen(page, f.sole.p);
    if (differsNear(shotA, shotB, c.x, c.y, 3) >= 20) seen++;
  }
  const aheadAtPlan = planned.footsteps.filter((f) => f.touch_down > tPlan).length;
  check(seen === planned.footsteps.length,
    `the plan (plan ${planned.plan}, ${planned.footsteps.length} footsteps, ${aheadAtPlan} ahead when it reached the page) is drawn: ` +
    `${seen} footsteps seen at their soles (plan.png)`);
  await page.screenshot({ path: path.join(out, 'plan_walking.png') });
  const ended = await waitFor('the walk to end', async () => {
    const w = (await stats(page)).walking;
    return w.find((x) => ['completed', 'aborted', 'fell', 'failed'].includes(x.status));
  }, 180000, 250);
  await sleep(1000);
  const dds = ddsStatus();
  const err = Math.hypot(dds.pelvis[0] - goal[0], dds.pelvis[1] - goal[1]);
  check(ended.status === 'completed' && err < 0.06,
    `the robot walked there: walk ${ended.status}, pelvis over DDS (${dds.pelvis}) ${(err * 100).toFixed(1)} cm from the goal, mode ${dds.mode}`);
  await page.screenshot({ path: path.join(out, 'walked.png') });
  const afterWalk = await stats(page);
  const landed = afterWalk.steps.filter((st) => st.plan === planned.plan && st.status === 'completed');
  const off = landed.map((st) => Math.hypot(...st.desired.p.map((v, i) => v - planned.footsteps[st.index].sole.p[i])));
  check(landed.length === planned.footsteps.length && Math.max(...off) < 1e-6,
    `every planned footstep landed where the plan drawn said: ${landed.length} of ${planned.footsteps.length} completed, largest offset ${(Math.max(...off) * 1e3).toFixed(4)} mm`);
  const track = await page.evaluate(() => ({ c: window.viewer.charts(), s: window.viewer.state(), j: Number(document.getElementById('joint').value || 0) }));
  check(track.c.samples > 50 && track.s.q_cmd.length === track.s.q.length && Number.isFinite(track.c.err_mrad) &&
    Math.abs(track.c.cmd - track.s.q_cmd[track.j]) < 1e-9 && Math.abs(track.c.err_mrad - 1e3 * (track.s.q_cmd[track.j] - track.s.q[track.j])) < 1e-6 &&
    track.c.max_err_mrad > 0,
    `the joint tracking charts: ${track.c.samples} samples of command vs measurement; joint ${track.j}: command ${track.c.cmd.toFixed(4)} rad, ` +
    `measured ${track.c.meas.toFixed(4)} rad, error ${track.c.err_mrad.toFixed(2)} mrad, largest over the joints ${track.c.max_err_mrad.toFixed(2)} mrad`);

  // 3. A block added beside the path and dragged onto it while walking: the server re-plans.
  await page.evaluate(() => window.viewer.lookAt([1.5, 0.15, 0.0], [1.2, -2.8, 2.3]));
  await page.click('[data-tool="add"]');
  from = (await stats(page)).replies.length;
  const blockAt = [0.55, 0.45];
  p = await clickPoint(page, [blockAt[0], blockAt[1], 0]);
  await page.mouse.click(p.x, p.y);
  const addReply = await replyTo(page, 'add_box', from);
  check(addReply.accepted, `add block (click with the add tool): ${addReply.accepted ? 'accepted' : addReply.reason}`);
  await waitFor('the block in the page', async () => (await stats(page)).terrain.length === 1, 10000);
  const block = (await stats(page)).terrain[0];
  await page.click('[data-tool="walk"]');
  const goal2 = [3.0, 0.1];
  const walksBefore = (await stats(page)).walking.length;
  from = (await stats(page)).replies.length;
  p = await clickPoint(page, [goal2[0], goal2[1], 0]);
  await page.mouse.click(p.x, p.y);
  const route2 = await replyTo(page, 'route', from);
  check(route2.accepted, `second route (click) to (${goal2}): ${route2.accepted ? 'accepted' : route2.reason}`);
  await page.click('[data-tool="move"]');
  // Onto the path ahead of the robot (the remaining path: the server re-plans around it).
  const now = await page.evaluate(() => window.viewer.state().pelvis.p);
  const target = [Math.round((now[0] + 1.0) * 100) / 100, 0.1];
  const a = await clickPoint(page, [block.center[0], block.center[1], block.top]);
  const b = await clickPoint(page, [target[0], target[1], block.top]);
  from = (await stats(page)).replies.length;
  await page.mouse.move(a.x, a.y);
  await page.mouse.down();
  for (let k = 1; k <= 2; ++k) await page.mouse.move(a.x + ((b.x - a.x) * k) / 2, a.y + ((b.y - a.y) * k) / 2);
  await page.mouse.up();
  const moveReply = await replyTo(page, 'move', from);
  check(moveReply.accepted, `the dragged block is moved on the server: ${moveReply.accepted ? 'accepted' : moveReply.reason}`);
  const replanned = await waitFor('a re-plan', async () => {
    const w = (await stats(page)).walking.slice(walksBefore);
    return w.find((x) => x.status === 'replanned' || x.status === 'failed' || x.status === 'completed');
  }, 60000, 100);
  check(replanned.status === 'replanned', `the dragged block produces a re-plan: walk status ${replanned.status}${replanned.detail ? ' (' + replanned.detail + ')' : ''}`);
  const moved = (await stats(page)).terrain[0];
  check(Math.hypot(moved.center[0] - target[0], moved.center[1] - target[1]) < 0.03,
    `the block is drawn where it was dropped: (${moved.center.map((v) => v.toFixed(3))}) for (${target})`);
  await page.screenshot({ path: path.join(out, 'replanned.png') });
  const end2 = await waitFor('the re-planned walk to end', async () =>
    (await stats(page)).walking.slice(walksBefore).find((x) => ['completed', 'aborted', 'fell', 'failed'].includes(x.status)), 180000, 250);
  console.log(`info the re-planned walk ended: ${end2.status}`);
  await page.screenshot({ path: path.join(out, 'after_replan.png') });

  // Reset from the page (the robot back at its start, standing), so that step 4 sees a robot at rest.
  from = (await stats(page)).replies.length;
  await page.click('[data-op="reset"]');
  const resetReply = await replyTo(page, 'reset', from);
  check(resetReply.accepted, `reset (button): ${resetReply.accepted ? 'accepted' : resetReply.reason}`);
  const cleared = await waitFor('the plan cleared by the reset', async () => { const pl = (await stats(page)).plan; return pl && pl.kind === 'none' ? pl : null; }, 10000);
  check(cleared.footsteps.length === 0 && (await stats(page)).planDrawn === 0, 'the reset clears the plan in the page (plan kind none)');
  // A terrain edit by another DDS client (walk-cli) appears in the page: the gateway lets control go first.
  from = (await stats(page)).replies.length;
  await page.click('[data-op="release_control"]');
  const released = await replyTo(page, 'release_control', from);
  check(released.accepted, `release control (button): ${released.accepted ? 'accepted' : released.reason}`);
  const cliOut = cli(['terrain', 'add', 'cli_block', '--center', '0.45,-0.35,0.015', '--size', '0.12,0.2,0.03', '--yaw', '0.4']);
  const other = await waitFor('the other client\'s block in the page', async () => (await stats(page)).terrain.find((o) => o.id === 'cli_block'), 15000);
  await page.evaluate(() => window.viewer.lookAt([0.35, -0.2, 0.05], [-0.4, -1.3, 0.8]));
  await sleep(300);
  await page.screenshot({ path: path.join(out, 'other_client_block.png') });
  const ob = await screen(page, [0.45, -0.35, 0.03]);
  const shot = decode(path.join(out, 'other_client_block.png'));
  const pix = (x, y) => { const i = 4 * (Math.round(y) * shot.width + Math.round(x)); return [shot.data[i], shot.data[i + 1], shot.data[i + 2]]; };
  const px = pix(ob.x, ob.y);
  check(Math.abs(other.top - 0.03) < 1e-9 && Math.abs(other.center[0] - 0.45) < 1e-9 && Math.abs(other.yaw - 0.4) < 1e-9 && px[0] > px[2] + 20,
    `a block added by walk-cli (${cliOut.trim().split('\n').pop()}) is in the page as the server rested it: top ${other.top} m, ` +
    `drawn at its projection (${ob.x.toFixed(0)}, ${ob.y.toFixed(0)}) in the block's colour rgb(${px})`);
  await page.close();
  // 4. A page without the token (and one with a wrong token) cannot command.
  let before = ddsStatus();
  for (let k = 0; k < 10; ++k) {  // the robot settles after the walk
    await sleep(1000);
    const s = ddsStatus();
    const settled = Math.hypot(s.pelvis[0] - before.pelvis[0], s.pelvis[1] - before.pelvis[1]) < 0.002;
    before = s;
    if (settled) break;
  }
  for (const [label, url] of [['no token', plainUrl], ['a wrong token', plainUrl + '?token=0123456789abcdef0123456789abcdef']]) {
    const watcher = await openPage(browser, url);
    await waitFor('the watching page', async () => (await stats(watcher)).states > 5, 30000);
    await watcher.evaluate(() => window.viewer.lookAt([0.6, 0.1, 0.15], [-0.2, -1.0, 0.7]));
    p = await clickPoint(watcher, [0.2, -0.3, 0]);
    // The click point is low in the view, where the alarm banner is drawn: the banner takes no
    // pointer events (CI once failed here when a fall alarm's banner caught all three clicks), and
    // clickPoint() fails naming any element over the point. A click that still sends nothing is
    // repeated (up to three) and said; the check below still needs the gateway's refusal.
    let r1 = null;
    for (let attempt = 0; attempt < 3 && !r1; ++attempt) {
      if (attempt > 0) console.log(`info a page with ${label}: click ${attempt + 1} on the ground (no reply to the one before)`);
      await watcher.mouse.click(p.x, p.y);
      r1 = await replyTo(watcher, 'route', 0, 45000).catch(() => null);
    }
    if (!r1) throw new Error(`a page with ${label}: no reply to route after 3 clicks on the ground`);
    await watcher.click('[data-op="reset"]');
    const r2 = await replyTo(watcher, 'reset', 0);
    check(!r1.accepted && r1.by === 'gateway' && /no command token/.test(r1.reason) && !r2.accepted && r2.by === 'gateway',
      `a page with ${label} cannot command: route and reset refused by the gateway: "${r1.reason}"`);
    await watcher.screenshot({ path: path.join(out, label === 'no token' ? 'no_token_refused.png' : 'wrong_token_refused.png') });
    await watcher.close();
  }
  await sleep(1500);
  const after = ddsStatus();
  check(Math.hypot(after.pelvis[0] - before.pelvis[0], after.pelvis[1] - before.pelvis[1]) < 0.01,
    `the robot did not move for them (pelvis over DDS ${before.pelvis} -> ${after.pelvis})`);

  // 5. The recording replays with a scrubber.
  viewer.p.kill('SIGTERM');
  await waitFor('walk-viewer to exit', () => viewer.p.exitCode !== null, 10000);
  const replay = await startViewer(['--replay', path.join(out, 'walk.jsonl')], 'walk-viewer-replay');
  const rp = await openPage(browser, replay.url.replace(/\?token=.*$/, ''));
  const nFrames = await waitFor('the recording in the page', async () => rp.evaluate(() => window.viewer.replayFrames || 0), 30000);
  await waitFor('the robot in the replay', async () => (await stats(rp)).robotLoaded, 30000);
  const x0 = await rp.evaluate(() => { window.viewer.showFrame(0); return window.viewer.state().pelvis.p[0]; });
  const xm = await rp.evaluate((n) => { const i = Math.floor(n * 0.5); document.getElementById('scrub').value = i; document.getElementById('scrub').dispatchEvent(new Event('input')); return window.viewer.state().pelvis.p[0]; }, nFrames);
  await rp.evaluate(() => window.viewer.lookAt([0.5, 0.05, 0.15], [-0.3, -1.1, 0.7]));
  await sleep(200);
  await rp.screenshot({ path: path.join(out, 'replay.png') });
  check(nFrames > 100 && xm > x0 + 0.1, `the recording replays: ${nFrames} frames, pelvis x ${x0.toFixed(3)} at the start, ${xm.toFixed(3)} halfway`);
  const replayPlan = await stats(rp);
  check(replayPlan.plan && replayPlan.planDrawn === replayPlan.plan.footsteps.length, `the recording replays the plan: ${replayPlan.planDrawn} footsteps drawn at frame ${Math.floor(nFrames * 0.5)}`);
  await rp.close();
  replay.p.kill('SIGTERM');

  // 7. A scenario report (walk-sim run --trajectory-hz 20 of small_stairs) replays in the page.
  if (simDone) {
    const code = await simDone;
    const reportFile = path.join(out, 'report', 'report.json');
    const report = JSON.parse(fs.readFileSync(reportFile, 'utf8'));
    const runR = report.runs[0];
    console.log(`info walk-sim exited ${code}: small_stairs ${runR.passed ? 'passed' : 'failed'} (${runR.summary})`);
    const rr = await startViewer(['--replay', reportFile], 'walk-viewer-report');
    const rq = await openPage(browser, rr.url.replace(/\?token=.*$/, ''));
    const n = await waitFor('the report in the page', async () => rq.evaluate(() => window.viewer.replayFrames || 0), 30000);
    await waitFor('the robot in the report replay', async () => (await stats(rq)).robotLoaded, 30000);
    const f0 = await rq.evaluate(() => { window.viewer.showFrame(0); return window.viewer.state(); });
    const fm = await rq.evaluate((n) => { const i = Math.floor(n * 0.45); document.getElementById('scrub').value = i; document.getElementById('scrub').dispatchEvent(new Event('input')); return window.viewer.state(); }, n);
    const rs = await stats(rq);
    const frameCount = runR.trajectory.frames.length;
    const mid = runR.trajectory.frames[Math.floor(n * 0.45)];
    await rq.evaluate(() => window.viewer.lookAt([0.5, 0.0, 0.1], [-0.2, -1.2, 0.8]));
    await sleep(300);
    await rq.screenshot({ path: path.join(out, 'report_replay.png') });
    check(n === frameCount && rs.terrain.length === runR.trajectory.terrain.objects.length && rs.terrain.length > 0 &&
      rs.planDrawn === runR.trajectory.footsteps.length && rs.planDrawn > 0 &&
      Math.abs(fm.pelvis.p[0] - mid.pelvis.p[0]) < 1e-4 && fm.pelvis.p[0] > f0.pelvis.p[0] + 0.1,
      `the scenario report replays: run '${runR.scenario}', ${n} frames (report ${frameCount}), ${rs.terrain.length} terrain objects, ` +
      `${rs.planDrawn} planned footsteps; scrubbed to 45 %: pelvis (${fm.pelvis.p.map((v) => v.toFixed(3))}) as the report's frame, from x ${f0.pelvis.p[0].toFixed(3)}`);
    await rq.close();
  }
} catch (e) {
  if (e.message !== 'draw only') {
    failed++;
    console.log(`FAIL ${e.stack}`);
  }
} finally {
  if (browser) await browser.close();
  for (const c of children) if (c.exitCode === null) c.kill('SIGTERM');
  await sleep(500);
  for (const c of children) if (c.exitCode === null) c.kill('SIGKILL');
}
console.log(`screenshots and logs: ${out}`);
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed === 0 && passed > 0 ? 0 : 1);
