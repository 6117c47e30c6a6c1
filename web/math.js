// Tiny 3D math: column-major 4x4 matrices (Float32Array, GL layout), quaternions [x, y, z, w].

export function identity() {
  const m = new Float32Array(16);
  m[0] = m[5] = m[10] = m[15] = 1;
  return m;
}

// out = a * b (apply b first).
export function multiply(a, b, out = new Float32Array(16)) {
  const r = new Float32Array(16);
  for (let c = 0; c < 4; c++) {
    for (let row = 0; row < 4; row++) {
      let s = 0;
      for (let k = 0; k < 4; k++) s += a[k * 4 + row] * b[c * 4 + k];
      r[c * 4 + row] = s;
    }
  }
  out.set(r);
  return out;
}

// Rigid transform from a rotation quaternion and a translation [x, y, z].
export function fromPose(q, t) {
  const [x, y, z, w] = q;
  const m = identity();
  m[0] = 1 - 2 * (y * y + z * z); m[1] = 2 * (x * y + w * z); m[2] = 2 * (x * z - w * y);
  m[4] = 2 * (x * y - w * z); m[5] = 1 - 2 * (x * x + z * z); m[6] = 2 * (y * z + w * x);
  m[8] = 2 * (x * z + w * y); m[9] = 2 * (y * z - w * x); m[10] = 1 - 2 * (x * x + y * y);
  m[12] = t[0]; m[13] = t[1]; m[14] = t[2];
  return m;
}

// m * diag(sx, sy, sz, 1), in place.
export function scale(m, s) {
  for (let i = 0; i < 3; i++) {
    m[i] *= s[0]; m[4 + i] *= s[1]; m[8 + i] *= s[2];
  }
  return m;
}

// Inverse of a rigid transform (rotation + translation, no scale).
export function invertRigid(m) {
  const r = identity();
  for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++) r[j * 4 + i] = m[i * 4 + j];
  for (let i = 0; i < 3; i++) {
    r[12 + i] = -(r[i] * m[12] + r[4 + i] * m[13] + r[8 + i] * m[14]);
  }
  return r;
}

// Camera-to-world matrix looking from eye at target with up vector `up` (GL: -z forward, y up).
export function lookAtCamera(eye, target, up) {
  const f = normalize(sub(target, eye));
  let s = cross(f, up);
  if (length(s) < 1e-9) s = cross(f, [1, 0, 0]);
  s = normalize(s);
  const u = cross(s, f);
  const m = identity();
  m.set([s[0], s[1], s[2], 0, u[0], u[1], u[2], 0, -f[0], -f[1], -f[2], 0, eye[0], eye[1], eye[2], 1]);
  return m;
}

export function perspective(fovY, aspect, near, far) {
  const f = 1 / Math.tan(fovY / 2);
  const m = new Float32Array(16);
  m[0] = f / aspect;
  m[5] = f;
  m[10] = (far + near) / (near - far);
  m[11] = -1;
  m[14] = (2 * far * near) / (near - far);
  return m;
}

// [x, y, z, w] = m * [p, 1].
export function transform(m, p) {
  const out = [0, 0, 0, 0];
  for (let r = 0; r < 4; r++) out[r] = m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r];
  return out;
}

export const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
export const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
export const length = (a) => Math.hypot(a[0], a[1], a[2]);
export const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
export function normalize(a) {
  const l = length(a) || 1;
  return [a[0] / l, a[1] / l, a[2] / l];
}

export function quatMultiply(a, b) {
  const [ax, ay, az, aw] = a, [bx, by, bz, bw] = b;
  return [
    aw * bx + ax * bw + ay * bz - az * by,
    aw * by - ax * bz + ay * bw + az * bx,
    aw * bz + ax * by - ay * bx + az * bw,
    aw * bw - ax * bx - ay * by - az * bz,
  ];
}

export const quatFromYaw = (yaw) => [0, 0, Math.sin(yaw / 2), Math.cos(yaw / 2)];

// Yaw about world z of the rotated x axis (as msg.rs Pose::yaw).
export function quatYaw([x, y, z, w]) {
  return Math.atan2(2 * (x * y + w * z), 1 - 2 * (y * y + z * z));
}

export function wrapAngle(a) {
  return a - 2 * Math.PI * Math.round(a / (2 * Math.PI));
}

// {x, y, z} objects of the JSON payloads to arrays.
export const v3 = (p) => [p.x ?? 0, p.y ?? 0, p.z ?? 0];
export const q4 = (q) => [q.x ?? 0, q.y ?? 0, q.z ?? 0, q.w ?? 1];
