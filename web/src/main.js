// The browser view of walk-server (docs/VIEWER.md): the robot from its URDF (urdf-loader), the
// terrain, footsteps, COG / ZMP, support polygon, status, charts (uPlot); commands over the
// WebSocket of walk-viewer (a page opened without ?token= only watches).
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { ColladaLoader } from 'three/examples/jsm/loaders/ColladaLoader.js';
import URDFLoader from 'urdf-loader';
import { makeCharts } from './charts.js';
import { TerrainView } from './terrain.js';
import { Overlays } from './overlays.js';

const $ = (id) => document.getElementById(id);
const token = new URLSearchParams(location.search).get('token') || '';

// ---- scene (world z up, like the server) -----------------------------------------------------
THREE.Object3D.DEFAULT_UP.set(0, 0, 1);
const container = $('view');
const renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
renderer.setPixelRatio(1);
container.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x30363d);
const camera = new THREE.PerspectiveCamera(45, 1, 0.01, 200);
camera.up.set(0, 0, 1);
camera.position.set(-0.9, -1.2, 0.8);
const controls = new OrbitControls(camera, renderer.domElement);
controls.mouseButtons = { LEFT: null, MIDDLE: THREE.MOUSE.DOLLY, RIGHT: THREE.MOUSE.ROTATE };
controls.target.set(0.2, 0, 0.15);
controls.update();
scene.add(new THREE.HemisphereLight(0xffffff, 0x444455, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 1.4);
sun.position.set(2, -3, 5);
scene.add(sun);
const ground = new THREE.Mesh(new THREE.PlaneGeometry(40, 40), new THREE.MeshStandardMaterial({ color: 0x59616b }));
ground.name = 'ground';
scene.add(ground);
const grid = new THREE.GridHelper(40, 400, 0x7a838d, 0x687078);
grid.rotation.x = Math.PI / 2;
grid.position.z = 0.0005;
scene.add(grid);

function resize() {
  const w = container.clientWidth, h = container.clientHeight;
  renderer.setSize(w, h);
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
}
window.addEventListener('resize', resize);
resize();

const terrain = new TerrainView(scene);
const overlays = new Overlays(scene);
const charts = makeCharts($('chart-zmp'), $('chart-joint'), $('chart-track'));

// ---- robot -------------------------------------------------------------------------------------
let hello = null, robot = null, rootOffset = new THREE.Matrix4(), lastState = null;
const stats = { states: 0, hello: 0, replies: [], walking: [], alarms: [], terrainRevision: -1, plans: 0 };
let planMsg = null;
function showPlan(m) {
  planMsg = m;
  overlays.plan(m, hello);
  const n = m ? m.footsteps.length : 0;
  $('plan').textContent = m && m.kind !== 'none' ? `plan ${m.plan} (${m.kind}${m.replanned ? ', re-planned' : ''}): ${n} footsteps` : 'none';
  if (lastState) overlays.planTime(lastState.t);
  dirty = true;
}

function loadRobot(h) {
  // robotLoaded once the URDF and every mesh it names have loaded.
  const manager = new THREE.LoadingManager(() => { dirty = true; window.viewer.robotLoaded = !!robot; });
  const loader = new URDFLoader(manager);
  // A COLLADA mesh is in its link's frame as the URDF gives it: three's ColladaLoader turns a Z_UP
  // file to Y up, which the URDF's z-up frames must not get.
  loader.loadMeshCb = (path, mgr, done) => {
    if (/\.dae$/i.test(path)) {
      new ColladaLoader(mgr).load(path, (dae) => {
        dae.scene.rotation.set(0, 0, 0);
        // <transparent opaque="A_ONE"> with alpha 0 (as some exporters write for opaque surfaces)
        // reads as fully transparent; a robot part is drawn opaque, as RViz (assimp) draws it.
        dae.scene.traverse((o) => {
          for (const m of o.material ? [].concat(o.material) : []) {
            if (m.opacity === 0) { m.opacity = 1; m.transparent = false; }
          }
        });
        done(dae.scene);
      }, undefined, (err) => done(null, err));
    } else {
      loader.defaultMeshLoader(path, mgr, done);
    }
  };
  loader.packages = h.packages || {};
  loader.load(h.urdf, (r) => {
    robot = r;
    scene.add(robot);
    // The state's pelvis pose is the root body's (walk::Model's first body); the URDF's root link
    // may be a frame welded to it (a massless base_link): keep the fixed offset between them.
    robot.updateMatrixWorld(true);
    const link = robot.links[h.root_link];
    if (link) rootOffset = link.matrixWorld.clone().invert().multiply(robot.matrixWorld);
    $('joint').innerHTML = h.joints.map((n, i) => `<option value="${i}">${n}</option>`).join('');
    if (lastState) applyState(lastState);
    if (planMsg) showPlan(planMsg);
    dirty = true;
  }, undefined, (err) => log(`robot ${h.urdf}: ${err}`, 'refused'));
}

const modeNames = ['standing', 'walking', 'paused', 'fallen'];
function applyState(s) {
  lastState = s;
  dirty = true;
  if (robot && hello) {
    for (let i = 0; i < hello.joints.length && i < s.q.length; ++i) robot.setJointValue(hello.joints[i], s.q[i]);
    const X = new THREE.Matrix4().compose(new THREE.Vector3(...s.pelvis.p), new THREE.Quaternion(...s.pelvis.q), new THREE.Vector3(1, 1, 1));
    X.multiply(rootOffset);
    X.decompose(robot.position, robot.quaternion, robot.scale);
  }
  overlays.update(s);
  overlays.planTime(s.t);
  $('mode').textContent = modeNames[s.mode] || s.mode;
  $('support').textContent = s.phase === 0 ? 'DSP (both feet)' : `SSP on ${s.stance === 0 ? 'left' : 'right'}`;
  $('step').textContent = s.step >= 0 ? `${s.step + 1} / ${s.steps}` : '-';
  $('time').textContent = `${s.t.toFixed(2)} s`;
  $('pelvis').textContent = s.pelvis.p.map((v) => v.toFixed(3)).join(', ');
}

// ---- log and status ----------------------------------------------------------------------------
function log(text, cls) {
  const d = document.createElement('div');
  if (cls) d.className = cls;
  d.textContent = text;
  $('log').prepend(d);
  while ($('log').childNodes.length > 200) $('log').lastChild.remove();
}
function banner(text) {
  $('banner').style.display = text ? 'block' : 'none';
  $('banner').textContent = text || '';
}

function onMessage(m) {
  switch (m.type) {
    case 'hello':
      hello = m;
      stats.hello++;
      $('robot-name').textContent = `${m.robot} / ${m.model}`;
      $('control').textContent = m.mode === 'replay' ? 'replay (no commands)' : m.commander ? 'this page may command' : 'watching only (no token)';
      $('scenario').innerHTML = (m.scenarios || []).map((n) => `<option>${n}</option>`).join('');
      if (!m.commander) { $('tools').style.opacity = 0.5; $('commands').style.opacity = 0.5; }
      if (!robot) loadRobot(m);
      if (m.mode === 'replay') startReplay(m);
      break;
    case 'state':
      stats.states++;
      applyState(m);
      charts.push(m);
      break;
    case 'terrain':
      stats.terrainRevision = m.revision;
      terrain.update(m);
      dirty = true;
      if (m.note) log(`terrain: ${m.note}`, 'alarm');
      break;
    case 'plan':
      stats.plans++;
      showPlan(m);
      break;
    case 'steps':
      stats.stepsMsg = m;
      overlays.steps(m.steps, hello);
      dirty = true;
      break;
    case 'scenario':
      $('scenario-name').textContent = `${m.name} (revision ${m.revision})`;
      break;
    case 'walking': {
      stats.walking.push(m);
      $('walk').textContent = `plan ${m.plan} ${m.status} ${m.steps_completed}/${m.steps_total}`;
      const extra = m.status === 'replanned' ? ` (${(m.replan_latency_s * 1e3).toFixed(1)} ms)` : '';
      log(`walk: plan ${m.plan} ${m.status}${extra}${m.detail ? ': ' + m.detail : ''}`, m.status === 'failed' || m.status === 'fell' ? 'refused' : '');
      break;
    }
    case 'alarm':
      stats.alarms.push(m);
      log(`alarm ${m.kind} ${m.source}: ${m.message}`, 'alarm');
      banner(`alarm ${m.kind}: ${m.message}`);
      break;
    case 'reply':
      stats.replies.push(m);
      if (m.accepted) {
        log(`${m.op}: accepted`, 'accepted');
      } else {
        log(`${m.op || 'request'} refused by the ${m.by}: ${m.reason}`, 'refused');
        banner(`${m.op || 'request'} refused: ${m.reason}`);
        setTimeout(() => banner(''), 6000);
      }
      break;
  }
}

// ---- connection --------------------------------------------------------------------------------
let ws = null, nextId = 1;
function connect() {
  ws = new WebSocket(`${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/ws${token ? '?token=' + encodeURIComponent(token) : ''}`);
  ws.onopen = () => { $('conn').textContent = 'open'; };
  ws.onclose = () => { $('conn').textContent = 'closed: reconnecting'; setTimeout(connect, 1000); };
  ws.onmessage = (e) => onMessage(JSON.parse(e.data));
}
function send(op, fields = {}) {
  const msg = { id: nextId++, op, ...fields };
  if (ws && ws.readyState === WebSocket.OPEN) ws.send(JSON.stringify(msg));
  else log(`${op}: not sent, the connection is not open`, 'refused');
  return msg.id;
}

// ---- interaction -------------------------------------------------------------------------------
let tool = 'walk';
for (const b of document.querySelectorAll('[data-tool]')) {
  b.onclick = () => {
    tool = b.dataset.tool;
    for (const o of document.querySelectorAll('[data-tool]')) o.classList.toggle('on', o === b);
  };
}
for (const b of document.querySelectorAll('[data-op]')) b.onclick = () => send(b.dataset.op);
$('load').onclick = () => send('load', { name: $('scenario').value });

const raycaster = new THREE.Raycaster();
function ndc(ev) {
  const r = renderer.domElement.getBoundingClientRect();
  return new THREE.Vector2(((ev.clientX - r.left) / r.width) * 2 - 1, -((ev.clientY - r.top) / r.height) * 2 + 1);
}
function groundPoint(ev, z = 0) {
  raycaster.setFromCamera(ndc(ev), camera);
  const p = new THREE.Vector3();
  return raycaster.ray.intersectPlane(new THREE.Plane(new THREE.Vector3(0, 0, 1), -z), p) ? p : null;
}
function blockAt(ev) {
  raycaster.setFromCamera(ndc(ev), camera);
  const hits = raycaster.intersectObjects(terrain.meshes(), false);
  return hits.length ? hits[0].object.userData.id : null;
}

let drag = null;
renderer.domElement.addEventListener('pointerdown', (ev) => {
  if (ev.button !== 0 || (hello && hello.mode === 'replay')) return;
  if (tool === 'walk') {
    const p = groundPoint(ev);
    if (p) drag = { kind: 'walk', start: p, end: p };
  } else if (tool === 'add') {
    const p = groundPoint(ev);
    const size = $('block-size').value.split(',').map(Number);
    if (p && size.length === 3) {
      const id = `block_${Date.now() % 100000}_${nextId}`;
      send('add_box', { object_id: id, center: [p.x, p.y, size[2] / 2], size });
    }
  } else if (tool === 'move') {
    const id = blockAt(ev);
    if (id) {
      const o = terrain.object(id);
      const p = groundPoint(ev, o.top);
      if (p) drag = { kind: 'move', id, start: p, end: p, z: o.top };
    }
  } else if (tool === 'delete') {
    const id = blockAt(ev);
    if (id) send('remove', { object_id: id });
  }
});
renderer.domElement.addEventListener('pointermove', (ev) => {
  if (!drag) return;
  const p = groundPoint(ev, drag.z || 0);
  if (!p) return;
  drag.end = p;
  if (drag.kind === 'walk') overlays.goal(drag.start, p);
  else terrain.preview(drag.id, p.x - drag.start.x, p.y - drag.start.y);
  dirty = true;
});
renderer.domElement.addEventListener('pointerup', () => {
  if (!drag) return;
  const d = drag;
  drag = null;
  const dx = d.end.x - d.start.x, dy = d.end.y - d.start.y;
  if (d.kind === 'walk') {
    // A drag longer than 3 cm gives the final heading; a click keeps the robot's heading.
    let yaw;
    if (Math.hypot(dx, dy) > 0.03) yaw = Math.atan2(dy, dx);
    else if (lastState) { const q = lastState.pelvis.q; yaw = Math.atan2(2 * (q[3] * q[2] + q[0] * q[1]), 1 - 2 * (q[1] * q[1] + q[2] * q[2])); }
    else yaw = 0;
    overlays.goal(d.start, d.end);
    send('route', { waypoints: [[d.start.x, d.start.y, yaw]] });
  } else if (d.kind === 'move') {
    terrain.preview(d.id, 0, 0);
    if (Math.hypot(dx, dy) > 0.002) send('move', { object_id: d.id, delta: [dx, dy, 0] });
  }
});

// ---- replay ------------------------------------------------------------------------------------
let frames = [], playing = false;
async function startReplay(h) {
  $('replay').style.display = 'block';
  $('tools').style.display = 'none';
  $('commands').style.display = 'none';
  const text = await (await fetch(h.recording)).text();
  const msgs = text.split('\n').filter((l) => l.trim()).map((l) => JSON.parse(l)).filter((m) => m.type !== 'recording');
  // Each state frame with the newest terrain / steps / walking message before it.
  let terrainMsg = null, stepsMsg = null, walkMsg = null, planM = null;
  for (const m of msgs) {
    if (m.type === 'terrain') terrainMsg = m;
    else if (m.type === 'steps') stepsMsg = m;
    else if (m.type === 'walking') walkMsg = m;
    else if (m.type === 'plan') planM = m;
    else if (m.type === 'scenario') $('scenario-name').textContent = `${m.name}${m.verdict ? ' - ' + m.verdict : ''}`;
    else if (m.type === 'state') frames.push({ state: m, terrain: terrainMsg, steps: stepsMsg, walking: walkMsg, plan: planM });
  }
  // A scenario report's last walking message is its verdict.
  if (h.report) log(`report ${h.report.file}: run '${h.report.run}' ${h.report.passed ? 'passed' : 'failed'}: ${h.report.summary}`, h.report.passed ? 'accepted' : 'refused');
  $('scrub').max = Math.max(0, frames.length - 1);
  $('scrub').oninput = () => showFrame(Number($('scrub').value));
  $('play').onclick = () => { playing = !playing; $('play').textContent = playing ? 'pause' : 'play'; };
  showFrame(0);
  window.viewer.replayFrames = frames.length;
}
let shownTerrain = null, shownSteps = null, shownPlan = null;
function showFrame(i) {
  const f = frames[i];
  if (!f) return;
  if (f.plan !== shownPlan) { showPlan(f.plan); shownPlan = f.plan; }
  if (f.terrain && f.terrain !== shownTerrain) { terrain.update(f.terrain); shownTerrain = f.terrain; }
  if (f.steps && f.steps !== shownSteps) { overlays.steps(f.steps.steps, hello); shownSteps = f.steps; }
  if (f.walking) $('walk').textContent = `plan ${f.walking.plan} ${f.walking.status} ${f.walking.steps_completed}/${f.walking.steps_total}`;
  applyState(f.state);
  $('replay-t').textContent = `${f.state.t.toFixed(2)} s (${i + 1}/${frames.length})`;
}
let lastTick = 0;
function replayTick(now) {
  if (playing && frames.length && now - lastTick > 1000 / 60) {
    lastTick = now;
    const i = Math.min(frames.length - 1, Number($('scrub').value) + 1);
    $('scrub').value = i;
    showFrame(i);
    if (i === frames.length - 1) playing = false;
  }
}

// ---- render loop and the hooks the end-to-end test reads ---------------------------------------
// Drawn when something changed (a state, the terrain, the camera), at most once per frame.
let dirty = true;
function redraw() { dirty = true; }
controls.addEventListener('change', redraw);
window.addEventListener('resize', redraw);
// ?fps=N caps the drawing rate (a software-rendered page on a slow machine keeps its input fast).
const maxFps = Number(new URLSearchParams(location.search).get('fps')) || 60;
let lastRender = 0;
function frame(now) {
  replayTick(now);
  if (dirty && now - lastRender >= 1000 / maxFps - 1) { dirty = false; lastRender = now; renderer.render(scene, camera); }
  requestAnimationFrame(frame);
}
window.viewer = {
  stats,
  robotLoaded: false,
  state: () => lastState,
  hello: () => hello,
  terrain: () => terrain.objects(),
  plan: () => overlays.planned(),
  charts: () => charts.read(),
  setPlanVisible(on) { overlays.setPlanVisible(on); renderer.render(scene, camera); },
  // CSS pixel position of a world point in the page (for clicks and the screenshot check).
  worldToScreen(p) {
    const v = new THREE.Vector3(...p).project(camera);
    const r = renderer.domElement.getBoundingClientRect();
    return { x: r.left + ((v.x + 1) / 2) * r.width, y: r.top + ((1 - v.y) / 2) * r.height, inside: Math.abs(v.z) <= 1 };
  },
  setRobotVisible(on) { if (robot) robot.visible = on; renderer.render(scene, camera); },
  setOverlaysVisible(on) { overlays.setVisible(on); terrain.setVisible(on); grid.visible = on; renderer.render(scene, camera); },
  lookAt(target, from) { controls.target.set(...target); camera.position.set(...from); controls.update(); renderer.render(scene, camera); },
  showFrame,
};
connect();
requestAnimationFrame(frame);
