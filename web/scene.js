// What the views draw: the robot from cockpit.json's links at their /tf poses, the static
// props, the ground data of the paper's Fig. 3b-c, and the cameras.

import * as M from './math.js';

export const COLORS = {
  sole: [0.35, 0.35, 0.38, 1],
  support: [0.15, 0.35, 0.9, 1],
  safe: [1.0, 0.55, 0.0, 1],
  com: [0.9, 0.1, 0.1, 1],
  zmp: [0.6, 0.2, 0.8, 1],
  head: [0.0, 0.75, 0.85, 1],
  cop: [0.95, 0.85, 0.1, 1],
  planned: [0.1, 0.7, 0.2, 1],
  ground: [0.56, 0.58, 0.54, 1],
};

// Local matrix of a SHAPE (its xyz/quat, then the unit geometry's scale).
function shapeMatrix(shape) {
  const m = M.fromPose(shape.quat || [0, 0, 0, 1], shape.xyz || [0, 0, 0]);
  if (shape.type === 'box') M.scale(m, shape.size);
  else if (shape.type === 'cylinder') M.scale(m, [shape.radius, shape.radius, shape.length]);
  else if (shape.type === 'sphere') M.scale(m, [shape.radius, shape.radius, shape.radius]);
  return m;
}

// {shapes: [{link, geom, local, color}], props: [{geom, matrix, color}], meshes: [{key, positions, indices}]}.
export function buildRobot(config) {
  const meshes = [];
  const prepare = (shape) => {
    let geom = shape.type;
    if (shape.type === 'mesh') {
      geom = `mesh${meshes.length}`;
      meshes.push({ key: geom, positions: shape.positions, indices: shape.indices });
    } else if (!['box', 'cylinder', 'sphere'].includes(shape.type)) {
      return null;
    }
    return { geom, local: shapeMatrix(shape), color: shape.rgba || [0.7, 0.7, 0.7, 1] };
  };
  const shapes = [];
  for (const link of config.links || []) {
    for (const s of link.shapes || []) {
      const p = prepare(s);
      if (p) shapes.push({ link: link.name, ...p });
    }
  }
  const props = [];
  for (const s of config.props || []) {
    const p = prepare({ type: 'box', ...s });
    if (p) props.push({ geom: p.geom, matrix: p.local, color: p.color });
  }
  return { shapes, props, meshes };
}

// /tf message -> Map(frame -> world matrix); merged into `into` (a frame keeps its last pose).
export function tfMatrices(msg, into = new Map()) {
  for (const t of msg.transforms || []) {
    into.set(t.child_frame_id, M.fromPose(M.q4(t.rotation), M.v3(t.translation)));
  }
  return into;
}

export function robotInstances(robot, frames) {
  const out = [];
  for (const s of robot.shapes) {
    const f = frames.get(s.link);
    if (f) out.push({ geom: s.geom, matrix: M.multiply(f, s.local), color: s.color });
  }
  return out.concat(robot.props);
}

const xy = (p) => [p.x, p.y];

// Sole rectangle corners (counter-clockwise) of a sole centre and yaw.
export function soleCorners(x, y, yaw, length, width) {
  const c = Math.cos(yaw), s = Math.sin(yaw), l = length / 2, w = width / 2;
  return [[l, w], [-l, w], [-l, -w], [l, -w]].map(([a, b]) => [x + c * a - s * b, y + s * a + c * b]);
}

// The ground picture: soles, support polygon, safe circle, head point, CoM, ZMP, CoP, footsteps.
export function groundData(data, config) {
  const st = data.state, g = { soles: [], polygon: [], safe: null, com: null, zmp: null, head: null, cop: [], planned: [] };
  const sole = config.sole || { length: 0.22, width: 0.14 };
  if (st && st.feet) {
    for (const foot of ['left', 'right']) {
      const f = st.feet[foot];
      if (f) g.soles.push({ foot, corners: soleCorners(f.position.x, f.position.y, f.yaw, sole.length, sole.width) });
    }
  } else {
    for (const [foot, frame] of [['left', 'l_sole'], ['right', 'r_sole']]) {
      const m = data.frames.get(frame);
      if (!m) continue;
      const yaw = Math.atan2(m[1], m[0]);
      g.soles.push({ foot, corners: soleCorners(m[12], m[13], yaw, sole.length, sole.width) });
    }
  }
  if (st) {
    g.polygon = (st.support_polygon || []).map(xy);
    g.com = xy(st.com);
    g.zmp = xy(st.zmp);
    g.head = xy(st.head.position);
    const l = st.feet.left.position, r = st.feet.right.position;
    // The stepper's support centre: the midpoint of the two sole centres (as /scene draws it).
    g.safe = { centre: [(l.x + r.x) / 2, (l.y + r.y) / 2], radius: config.safe_radius ?? 0.07 };
  }
  const scene = data.sceneEntities;
  if (scene) {
    const pts = (id) => scene.get(id)?.lines?.[0]?.points?.map(xy);
    const sphere = (id) => scene.get(id)?.spheres?.map((s) => xy(s.pose.position));
    if (!g.polygon.length && pts('support_polygon')) g.polygon = pts('support_polygon');
    if (pts('safe_circle')) g.safe = { ...(g.safe || {}), points: pts('safe_circle') };
    g.com = g.com || sphere('com')?.[0] || null;
    g.zmp = g.zmp || sphere('zmp')?.[0] || null;
    g.head = g.head || sphere('head_projection')?.[0] || null;
    g.cop = sphere('cop') || [];
  }
  const fs = data.footsteps;
  if (fs) {
    g.planned = (fs.planned || []).slice(fs.executed || 0).map((f) => ({
      foot: f.foot, corners: soleCorners(f.position.x, f.position.y, f.yaw, sole.length, sole.width),
    }));
  }
  return g;
}

// The ground picture as coloured 3D line segments (for the 3D views) and marker spheres.
export function groundOverlay(g) {
  const pos = [], col = [], z = 0.003;
  const loop = (pts, c) => {
    for (let i = 0; i < pts.length; i++) {
      const a = pts[i], b = pts[(i + 1) % pts.length];
      pos.push(a[0], a[1], z, b[0], b[1], z);
      col.push(...c, ...c);
    }
  };
  for (const s of g.soles) loop(s.corners, COLORS.sole);
  for (const s of g.planned) loop(s.corners, COLORS.planned);
  if (g.polygon.length > 1) loop(g.polygon, COLORS.support);
  if (g.safe) loop(circlePoints(g.safe), COLORS.safe);
  const dot = (p, c) => {
    const m = M.fromPose([0, 0, 0, 1], [p[0], p[1], 0.006]);
    return { geom: 'sphere', matrix: M.scale(m, [0.012, 0.012, 0.006]), color: c };
  };
  const instances = [];
  if (g.com) instances.push(dot(g.com, COLORS.com));
  if (g.zmp) instances.push(dot(g.zmp, COLORS.zmp));
  if (g.head) instances.push(dot(g.head, COLORS.head));
  return { lines: { positions: new Float32Array(pos), colors: new Float32Array(col) }, instances };
}

export function circlePoints(safe, n = 48) {
  if (safe.points && safe.points.length > 2) return safe.points;
  const out = [];
  for (let k = 0; k < n; k++) {
    const a = (2 * Math.PI * k) / n;
    out.push([safe.centre[0] + safe.radius * Math.cos(a), safe.centre[1] + safe.radius * Math.sin(a)]);
  }
  return out;
}

export function groundInstance(centre) {
  const m = M.fromPose([0, 0, 0, 1], [centre[0], centre[1], -0.006]);
  return { geom: 'box', matrix: M.scale(m, [80, 80, 0.01]), color: COLORS.ground };
}

// GL camera axes in the camera frame (x forward, y left, z up): GL x = -y, GL y = z, GL z = -x.
const FRAME_TO_GL = new Float32Array([0, -1, 0, 0, 0, 0, 1, 0, -1, 0, 0, 0, 0, 0, 0, 1]);

// {view, proj, viewProj} of the head camera, or null before its frame is known.
export function headCamera(frames, cam, aspect) {
  const f = frames.get(cam.frame || 'head_camera');
  if (!f) return null;
  const view = M.invertRigid(M.multiply(f, FRAME_TO_GL));
  const proj = M.perspective(cam.fov_y || 0.7854, aspect, cam.near || 0.02, cam.far || 40);
  return { view, proj, viewProj: M.multiply(proj, view), eye: [f[12], f[13], f[14]] };
}

// Follows the base from behind and above; position and yaw smoothed (time constant tau s).
export class ChaseCamera {
  constructor({ back = 2.4, up = 1.25, lookUp = 0.15, tau = 0.6 } = {}) {
    Object.assign(this, { back, up, lookUp, tau });
    this.target = null;
    this.yaw = 0;
  }

  update(basePos, baseYaw, dt) {
    if (!this.target) { this.target = basePos.slice(); this.yaw = baseYaw; }
    const a = 1 - Math.exp(-Math.max(dt, 0) / this.tau);
    for (let i = 0; i < 3; i++) this.target[i] += a * (basePos[i] - this.target[i]);
    this.yaw += a * M.wrapAngle(baseYaw - this.yaw);
  }

  camera(aspect) {
    const t = this.target || [0, 0, 0.7], c = Math.cos(this.yaw), s = Math.sin(this.yaw);
    const eye = [t[0] - c * this.back, t[1] - s * this.back, t[2] + this.up];
    const view = M.invertRigid(M.lookAtCamera(eye, [t[0], t[1], t[2] + this.lookUp], [0, 0, 1]));
    const proj = M.perspective(0.8, aspect, 0.05, 80);
    return { view, proj, viewProj: M.multiply(proj, view), eye };
  }
}

// Pixel [x, y] (relative to a w x h viewport) of a world point, or null behind the camera.
export function projectPoint(viewProj, p, w, h) {
  const [x, y, , cw] = M.transform(viewProj, p);
  if (cw <= 1e-9) return null;
  return [((x / cw + 1) / 2) * w, ((1 - y / cw) / 2) * h];
}
