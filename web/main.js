// The cockpit: loads cockpit.json, connects to the live server's Foxglove WebSocket, draws the
// three views (head camera, follow camera, top view) and the HUD, and publishes the input.

import { FoxgloveClient } from './foxglove.js';
import { Renderer } from './render.js';
import { TopView } from './topview.js';
import { Input } from './input.js';
import { Hud } from './hud.js';
import * as S from './scene.js';
import { v3, q4, quatYaw } from './math.js';

const TOKEN = new URLSearchParams(location.search).get('token') || '';
// "connected" means these are subscribed (the robot and its state can be drawn).
const REQUIRED_TOPICS = ['/tf', '/controller/state'];
const VIEW_NAMES = { head: 'head camera', chase: 'follow camera', top: 'top view' };
const MESSAGE_MS = 10000;

// Everything a browser test may read; fields are updated in place.
const cockpit = (window.cockpit = {
  config: null,
  state: null, health: null, footsteps: null, scene: null, inputRaw: null, viewStatus: null,
  lastTf: null, frames: new Map(), sceneEntities: new Map(), timeNs: null,
  connected: false, frameCount: 0, messageCount: 0,
  token: TOKEN !== '', axes: [0, 0, 0, 0, 0, 0], sequence: 0, published: 0,
  slots: { main: 'head', left: 'chase', right: 'top' },
  error: null,
  project: () => null,
  swap: (slot) => swap(slot),
});
// HUD fields not part of the test surface.
const ui = { statusText: 'loading cockpit.json…', statusState: 'loading', message: '', messageAt: 0, healthAt: 0 };

async function loadConfig() {
  for (;;) {
    try {
      const r = await fetch('cockpit.json', { cache: 'no-store' });
      if (!r.ok) throw new Error(`HTTP ${r.status}`);
      return await r.json();
    } catch (e) {
      ui.statusText = `no cockpit.json (${e.message}), retrying`;
      document.getElementById('status').textContent = ui.statusText;
      await new Promise((res) => setTimeout(res, 2000));
    }
  }
}

function say(text) {
  ui.message = text;
  ui.messageAt = performance.now();
}

function swap(slot) {
  const s = cockpit.slots;
  if (slot !== 'left' && slot !== 'right') return;
  [s.main, s[slot]] = [s[slot], s.main];
}

// V: the left inset to the main view, the right inset to the left, the main view to the right.
function cycle() {
  const s = cockpit.slots;
  [s.main, s.left, s.right] = [s.left, s.right, s.main];
}

function connect(config) {
  const url = config.websocket || `ws://${location.hostname}:8765`;
  const client = new FoxgloveClient(url);
  const update = () => {
    const subscribed = REQUIRED_TOPICS.every((t) => client.isSubscribed(t));
    cockpit.connected = client.state === 'open' && !!client.serverInfo && subscribed;
    if (cockpit.connected) [ui.statusText, ui.statusState] = ['connected', 'connected'];
    else if (client.state === 'open') [ui.statusText, ui.statusState] = ['subscribing…', 'connecting'];
    else if (client.state === 'connecting') [ui.statusText, ui.statusState] = [`connecting to ${url}…`, 'connecting'];
    else [ui.statusText, ui.statusState] = [client.offlineText, 'offline'];
    // At once, not at the next frame: #status and cockpit.connected always agree.
    const el = document.getElementById('status');
    setText(el, ui.statusText);
    el.dataset.state = ui.statusState;
  };
  client.onChange = update;
  client.onServerStatus = (m) => say(`server: ${m.message}`);
  client.onTime = (ns) => { cockpit.timeNs = ns; };
  const on = (topic, fn) => client.subscribe(topic, (msg, t) => { cockpit.messageCount++; fn(msg, t); });
  on('/tf', (m) => { cockpit.lastTf = m; S.tfMatrices(m, cockpit.frames); });
  on('/scene', (m) => {
    cockpit.scene = m;
    for (const e of m.entities || []) cockpit.sceneEntities.set(e.id, e);
    for (const d of m.deletions || []) if (d.id) cockpit.sceneEntities.delete(d.id);
  });
  on('/controller/state', (m) => { cockpit.state = m; });
  on('/controller/footsteps', (m) => { cockpit.footsteps = m; });
  on('/input/raw', (m) => { cockpit.inputRaw = m; });
  on('/live/health', (m) => { cockpit.health = m; ui.healthAt = performance.now(); });
  on('/view/status', (m) => { cockpit.viewStatus = m; });
  on('/log', (m) => { if (m.level >= 3) say(m.message); });
  if (TOKEN) {
    if (config.mode === 'view') client.advertise(config.playback_topic || '/cockpit/playback', 'headsteer.Playback');
    else client.advertise(config.input_topic || '/cockpit/input', 'headsteer.CockpitInput');
  }
  client.connect();
  return client;
}

function startPublishing(config, client, input) {
  const topic = config.input_topic || '/cockpit/input';
  const period = Math.max(1, Math.round(1000 / (config.publish_hz || 100)));
  setInterval(() => {
    const axes = input.axes();
    cockpit.axes = axes;
    // Only a visible, connected page with a token steers; hidden, the server's watchdog stops the head.
    if (!TOKEN || config.mode === 'view' || !cockpit.connected || document.visibilityState !== 'visible') return;
    const msg = { token: TOKEN, sequence: cockpit.sequence + 1, axes, buttons: 0 };
    if (client.publish(topic, msg)) {
      cockpit.sequence = msg.sequence;
      cockpit.published++;
    }
  }, period);
}

function basePose() {
  const st = cockpit.state;
  if (st && st.base) {
    const q = q4(st.base.orientation);
    return { pos: v3(st.base.position), yaw: quatYaw(q) };
  }
  const f = cockpit.frames.get('BODY');
  if (f) return { pos: [f[12], f[13], f[14]], yaw: Math.atan2(f[1], f[0]) };
  return { pos: [0, 0, 0.7], yaw: 0 };
}

async function main() {
  const config = await loadConfig();
  cockpit.config = config;
  const robot = S.buildRobot(config);
  const glCanvas = document.getElementById('main');
  const topCanvas = document.getElementById('top');
  let renderer = null;
  try {
    renderer = new Renderer(glCanvas);
    for (const m of robot.meshes) renderer.addMesh(m.key, m.positions, m.indices);
  } catch (e) {
    cockpit.error = String(e.message || e);
    console.error(e);
  }
  const top = new TopView(topCanvas);
  const input = new Input(window);
  const hud = new Hud(config);
  const client = connect(config);
  const chase = new S.ChaseCamera();
  const insets = { left: document.getElementById('inset-left'), right: document.getElementById('inset-right') };

  input.onKey = (code) => { if (code === 'KeyV') cycle(); };
  for (const slot of ['left', 'right']) insets[slot].addEventListener('click', () => swap(slot));
  hud.onPlayback = (op, time, speed) => {
    const topic = config.playback_topic || '/cockpit/playback';
    if (!client.publish(topic, { token: TOKEN, op, time, speed })) say('playback: not connected');
  };
  startPublishing(config, client, input);

  const cams = {};
  let last = performance.now();
  const frame = (now) => {
    const dt = Math.min(0.2, (now - last) / 1000);
    last = now;
    const W = glCanvas.clientWidth, H = glCanvas.clientHeight;
    const rects = { main: [0, 0, W, H] };
    for (const slot of ['left', 'right']) {
      const r = insets[slot].getBoundingClientRect();
      rects[slot] = [r.left, r.top, r.width, r.height];
    }
    const base = basePose();
    chase.update(base.pos, base.yaw, dt);
    const g = S.groundData(cockpit, config);
    let shared = null; // robot + overlay instances, built once for both 3D views
    if (renderer) renderer.beginFrame();
    for (const slot of ['main', 'left', 'right']) {
      const view = cockpit.slots[slot], rect = rects[slot];
      if (slot !== 'main') setText(insets[slot].querySelector('.caption'), VIEW_NAMES[view]);
      if (view === 'top') {
        top.layout(rect, window.devicePixelRatio || 1);
        topCanvas.style.zIndex = slot === 'main' ? '0' : '2'; // under the GL canvas when main
        top.draw(g, dt);
        cams[slot] = { top: true };
        continue;
      }
      if (!renderer) continue;
      const aspect = rect[2] / Math.max(1, rect[3]);
      const cam = (view === 'head' && S.headCamera(cockpit.frames, config.camera || {}, aspect)) || chase.camera(aspect);
      if (!shared) {
        const overlay = S.groundOverlay(g);
        shared = { instances: S.robotInstances(robot, cockpit.frames).concat(overlay.instances), lines: overlay.lines };
      }
      const gridOffset = [Math.round(base.pos[0]), Math.round(base.pos[1]), 0];
      renderer.drawView({
        rect, viewProj: cam.viewProj, lines: shared.lines, gridOffset,
        instances: [S.groundInstance(gridOffset), ...shared.instances],
      });
      cams[slot] = { viewProj: cam.viewProj, w: rect[2], h: rect[3] };
    }
    setText(document.getElementById('main-caption'), VIEW_NAMES[cockpit.slots.main] +
      (cockpit.slots.main === 'head' && !cockpit.frames.has((config.camera || {}).frame || 'head_camera') ? ' (waiting for /tf)' : ''));
    if (ui.message && now - ui.messageAt > MESSAGE_MS) ui.message = '';
    hud.setCanPublish(!!TOKEN && client.canPublish(config.playback_topic || '/cockpit/playback'));
    hud.update({
      ...cockpit, ...ui, localAxes: cockpit.axes,
      tokenNote: !TOKEN ? 'view only (no token)' : config.mode === 'view' ? 'playback control' :
        `steering: keyboard${input.padNote ? ` + gamepad ${input.padNote}` : ''}`,
    }, now);
    cockpit.frameCount++;
    requestAnimationFrame(frame);
  };
  // World point ([x, y, z] or {x, y, z}) -> CSS pixel [x, y] in the main view, or null.
  cockpit.project = (point) => {
    const c = cams.main, p = Array.isArray(point) ? point : [point.x, point.y, point.z ?? 0];
    if (!c) return null;
    if (c.top) return top.project(p);
    return S.projectPoint(c.viewProj, p, c.w, c.h);
  };
  requestAnimationFrame(frame);
}

function setText(el, text) {
  if (el && el.textContent !== text) el.textContent = text;
}

main().catch((e) => {
  cockpit.error = String(e.message || e);
  console.error(e);
});
