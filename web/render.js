// A small WebGL2 renderer: instanced unit boxes, cylinders (axis z), spheres and triangle
// meshes with Lambert shading (one directional light + ambient), coloured lines, a ground grid.
// One canvas draws several views (viewport + scissor); what no view covers stays transparent.

const LIT_VS = `#version 300 es
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in mat4 aModel;
layout(location = 6) in vec4 aColor;
uniform mat4 uViewProj;
out vec3 vNormal;
out vec4 vColor;
void main() {
  mat3 m = mat3(aModel);
  // Inverse transpose of R*S is R*S^-1 = m * S^-2: scaled shapes keep correct normals.
  vec3 s2 = vec3(dot(m[0], m[0]), dot(m[1], m[1]), dot(m[2], m[2]));
  vNormal = m * (aNormal / max(s2, vec3(1e-12)));
  vColor = aColor;
  gl_Position = uViewProj * aModel * vec4(aPos, 1.0);
}`;

const LIT_FS = `#version 300 es
precision highp float;
in vec3 vNormal;
in vec4 vColor;
uniform vec3 uLight;
uniform float uAmbient;
out vec4 outColor;
void main() {
  vec3 n = normalize(vNormal);
  if (!gl_FrontFacing) n = -n; // meshes are drawn two-sided
  float d = max(dot(n, uLight), 0.0);
  outColor = vec4(vColor.rgb * (uAmbient + (1.0 - uAmbient) * d), vColor.a);
}`;

const LINE_VS = `#version 300 es
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec4 aColor;
uniform mat4 uViewProj;
uniform vec3 uOffset;
out vec4 vColor;
void main() {
  vColor = aColor;
  gl_Position = uViewProj * vec4(aPos + uOffset, 1.0);
}`;

const LINE_FS = `#version 300 es
precision highp float;
in vec4 vColor;
out vec4 outColor;
void main() { outColor = vColor; }`;

const FLOATS_PER_INSTANCE = 20; // mat4 + rgba

function compile(gl, vs, fs) {
  const prog = gl.createProgram();
  for (const [type, src] of [[gl.VERTEX_SHADER, vs], [gl.FRAGMENT_SHADER, fs]]) {
    const sh = gl.createShader(type);
    gl.shaderSource(sh, src);
    gl.compileShader(sh);
    if (!gl.getShaderParameter(sh, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(sh));
    gl.attachShader(prog, sh);
  }
  gl.linkProgram(prog);
  if (!gl.getProgramParameter(prog, gl.LINK_STATUS)) throw new Error(gl.getProgramInfoLog(prog));
  return prog;
}

function boxGeometry() {
  const p = [], n = [], idx = [];
  for (let axis = 0; axis < 3; axis++) {
    for (const sign of [1, -1]) {
      const u = (axis + 1) % 3, v = (axis + 2) % 3, base = p.length / 3;
      for (const [a, b] of [[-1, -1], [1, -1], [1, 1], [-1, 1]]) {
        const q = [0, 0, 0], nn = [0, 0, 0];
        q[axis] = 0.5 * sign; q[u] = 0.5 * a * sign; q[v] = 0.5 * b;
        nn[axis] = sign;
        p.push(...q); n.push(...nn);
      }
      idx.push(base, base + 1, base + 2, base, base + 2, base + 3);
    }
  }
  return { positions: p, normals: n, indices: idx };
}

function cylinderGeometry(seg = 24) {
  const p = [], n = [], idx = [];
  for (let i = 0; i <= seg; i++) {
    const a = (2 * Math.PI * i) / seg, c = Math.cos(a), s = Math.sin(a);
    p.push(c, s, -0.5, c, s, 0.5); n.push(c, s, 0, c, s, 0);
    if (i < seg) { const k = 2 * i; idx.push(k, k + 2, k + 1, k + 1, k + 2, k + 3); }
  }
  for (const z of [0.5, -0.5]) {
    const centre = p.length / 3;
    p.push(0, 0, z); n.push(0, 0, Math.sign(z));
    for (let i = 0; i <= seg; i++) {
      const a = (2 * Math.PI * i) / seg;
      p.push(Math.cos(a), Math.sin(a), z); n.push(0, 0, Math.sign(z));
      if (i < seg) {
        const k = centre + 1 + i;
        if (z > 0) idx.push(centre, k, k + 1); else idx.push(centre, k + 1, k);
      }
    }
  }
  return { positions: p, normals: n, indices: idx };
}

function sphereGeometry(rings = 12, seg = 24) {
  const p = [], n = [], idx = [];
  for (let r = 0; r <= rings; r++) {
    const th = (Math.PI * r) / rings;
    for (let i = 0; i <= seg; i++) {
      const ph = (2 * Math.PI * i) / seg;
      const x = Math.sin(th) * Math.cos(ph), y = Math.sin(th) * Math.sin(ph), z = Math.cos(th);
      p.push(x, y, z); n.push(x, y, z);
      if (r < rings && i < seg) {
        const k = r * (seg + 1) + i;
        idx.push(k, k + seg + 1, k + 1, k + 1, k + seg + 1, k + seg + 2);
      }
    }
  }
  return { positions: p, normals: n, indices: idx };
}

// Flat-shaded triangle soup of an indexed mesh (normals per face; no winding assumed).
function meshGeometry(positions, indices) {
  const p = [], n = [], idx = [];
  for (let t = 0; t + 2 < indices.length; t += 3) {
    const v = [0, 1, 2].map((k) => positions.slice(3 * indices[t + k], 3 * indices[t + k] + 3));
    const e1 = [0, 1, 2].map((i) => v[1][i] - v[0][i]), e2 = [0, 1, 2].map((i) => v[2][i] - v[0][i]);
    let nx = e1[1] * e2[2] - e1[2] * e2[1], ny = e1[2] * e2[0] - e1[0] * e2[2], nz = e1[0] * e2[1] - e1[1] * e2[0];
    const l = Math.hypot(nx, ny, nz) || 1;
    nx /= l; ny /= l; nz /= l;
    for (const q of v) { idx.push(p.length / 3); p.push(...q); n.push(nx, ny, nz); }
  }
  return { positions: p, normals: n, indices: idx };
}

export class Renderer {
  constructor(canvas) {
    this.canvas = canvas;
    const gl = canvas.getContext('webgl2', { antialias: true, alpha: true, premultipliedAlpha: true, preserveDrawingBuffer: true });
    if (!gl) throw new Error('WebGL2 is not available');
    this.gl = gl;
    this.lit = compile(gl, LIT_VS, LIT_FS);
    this.line = compile(gl, LINE_VS, LINE_FS);
    this.u = {
      litViewProj: gl.getUniformLocation(this.lit, 'uViewProj'),
      light: gl.getUniformLocation(this.lit, 'uLight'),
      ambient: gl.getUniformLocation(this.lit, 'uAmbient'),
      lineViewProj: gl.getUniformLocation(this.line, 'uViewProj'),
      offset: gl.getUniformLocation(this.line, 'uOffset'),
    };
    this.geoms = new Map();
    this.addGeometry('box', boxGeometry(), true);
    this.addGeometry('cylinder', cylinderGeometry(), true);
    this.addGeometry('sphere', sphereGeometry(), true);
    this.grid = this.makeLines(gridLines(), gl.STATIC_DRAW);
    this.dynLines = this.makeLines({ positions: new Float32Array(0), colors: new Float32Array(0) }, gl.DYNAMIC_DRAW);
    this.light = normalize3([0.35, 0.25, 1.0]);
    this.ambient = 0.38;
    this.dpr = 1;
  }

  // `cull`: closed outward-wound shapes; back faces are culled, so a camera inside one sees through it.
  addGeometry(key, g, cull = false) {
    const gl = this.gl;
    const vao = gl.createVertexArray();
    gl.bindVertexArray(vao);
    const buf = (data, loc, size) => {
      const b = gl.createBuffer();
      gl.bindBuffer(gl.ARRAY_BUFFER, b);
      gl.bufferData(gl.ARRAY_BUFFER, new Float32Array(data), gl.STATIC_DRAW);
      gl.enableVertexAttribArray(loc);
      gl.vertexAttribPointer(loc, size, gl.FLOAT, false, 0, 0);
    };
    buf(g.positions, 0, 3);
    buf(g.normals, 1, 3);
    const ibo = gl.createBuffer();
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, ibo);
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, new Uint32Array(g.indices), gl.STATIC_DRAW);
    const inst = gl.createBuffer();
    gl.bindBuffer(gl.ARRAY_BUFFER, inst);
    const stride = FLOATS_PER_INSTANCE * 4;
    for (let c = 0; c < 5; c++) {
      gl.enableVertexAttribArray(2 + c);
      gl.vertexAttribPointer(2 + c, 4, gl.FLOAT, false, stride, c * 16);
      gl.vertexAttribDivisor(2 + c, 1);
    }
    gl.bindVertexArray(null);
    this.geoms.set(key, { vao, inst, count: g.indices.length, cull, data: new Float32Array(0) });
  }

  addMesh(key, positions, indices) {
    this.addGeometry(key, meshGeometry(positions, indices), false);
  }

  makeLines({ positions, colors }, usage) {
    const gl = this.gl;
    const vao = gl.createVertexArray();
    gl.bindVertexArray(vao);
    const pos = gl.createBuffer(), col = gl.createBuffer();
    gl.bindBuffer(gl.ARRAY_BUFFER, pos);
    gl.bufferData(gl.ARRAY_BUFFER, positions, usage);
    gl.enableVertexAttribArray(0);
    gl.vertexAttribPointer(0, 3, gl.FLOAT, false, 0, 0);
    gl.bindBuffer(gl.ARRAY_BUFFER, col);
    gl.bufferData(gl.ARRAY_BUFFER, colors, usage);
    gl.enableVertexAttribArray(1);
    gl.vertexAttribPointer(1, 4, gl.FLOAT, false, 0, 0);
    gl.bindVertexArray(null);
    return { vao, pos, col, count: positions.length / 3 };
  }

  // Matches the drawing buffer to the canvas' CSS size times the device pixel ratio; clears it.
  beginFrame() {
    const gl = this.gl, c = this.canvas;
    this.dpr = window.devicePixelRatio || 1;
    const w = Math.max(1, Math.round(c.clientWidth * this.dpr)), h = Math.max(1, Math.round(c.clientHeight * this.dpr));
    if (c.width !== w || c.height !== h) { c.width = w; c.height = h; }
    gl.disable(gl.SCISSOR_TEST);
    gl.viewport(0, 0, w, h);
    gl.clearColor(0, 0, 0, 0);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
  }

  // view: {rect: [x, y, w, h] CSS px from the canvas' top left, viewProj, clear: [r, g, b],
  // instances: [{geom, matrix, color}], lines: {positions, colors}, gridOffset: [x, y, z]}.
  drawView(view) {
    const gl = this.gl, d = this.dpr;
    const [x, y, w, h] = view.rect;
    const px = [Math.round(x * d), Math.round(this.canvas.height - (y + h) * d), Math.round(w * d), Math.round(h * d)];
    gl.enable(gl.SCISSOR_TEST);
    gl.viewport(...px);
    gl.scissor(...px);
    const c = view.clear || [0.62, 0.74, 0.86];
    gl.clearColor(c[0], c[1], c[2], 1);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    gl.enable(gl.DEPTH_TEST);
    gl.depthFunc(gl.LEQUAL);

    const opaque = new Map(), clear = new Map();
    for (const inst of view.instances) {
      const target = inst.color[3] < 0.999 ? clear : opaque;
      if (!target.has(inst.geom)) target.set(inst.geom, []);
      target.get(inst.geom).push(inst);
    }
    gl.useProgram(this.lit);
    gl.uniformMatrix4fv(this.u.litViewProj, false, view.viewProj);
    gl.uniform3fv(this.u.light, this.light);
    gl.uniform1f(this.u.ambient, this.ambient);
    gl.disable(gl.BLEND);
    gl.depthMask(true);
    this.drawBatches(opaque);

    this.drawLineSets(view);

    // Alpha onto an opaque background keeps the canvas opaque (alpha: src + dst(1 - src)).
    gl.useProgram(this.lit);
    gl.enable(gl.BLEND);
    gl.blendFuncSeparate(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA, gl.ONE, gl.ONE_MINUS_SRC_ALPHA);
    gl.depthMask(false);
    this.drawBatches(clear);
    gl.depthMask(true);
    gl.disable(gl.BLEND);
  }

  drawBatches(batches) {
    const gl = this.gl;
    for (const [key, list] of batches) {
      const g = this.geoms.get(key);
      if (!g) continue;
      const need = list.length * FLOATS_PER_INSTANCE;
      if (g.data.length < need) g.data = new Float32Array(need * 2);
      list.forEach((inst, i) => {
        g.data.set(inst.matrix, i * FLOATS_PER_INSTANCE);
        g.data.set(inst.color, i * FLOATS_PER_INSTANCE + 16);
      });
      gl.bindBuffer(gl.ARRAY_BUFFER, g.inst);
      gl.bufferData(gl.ARRAY_BUFFER, g.data.subarray(0, need), gl.DYNAMIC_DRAW);
      if (g.cull) gl.enable(gl.CULL_FACE); else gl.disable(gl.CULL_FACE);
      gl.bindVertexArray(g.vao);
      gl.drawElementsInstanced(gl.TRIANGLES, g.count, gl.UNSIGNED_INT, 0, list.length);
    }
    gl.bindVertexArray(null);
    gl.disable(gl.CULL_FACE);
  }

  drawLineSets(view) {
    const gl = this.gl;
    gl.useProgram(this.line);
    gl.uniformMatrix4fv(this.u.lineViewProj, false, view.viewProj);
    gl.enable(gl.BLEND);
    gl.blendFuncSeparate(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA, gl.ONE, gl.ONE_MINUS_SRC_ALPHA);
    gl.uniform3fv(this.u.offset, view.gridOffset || [0, 0, 0]);
    gl.bindVertexArray(this.grid.vao);
    gl.drawArrays(gl.LINES, 0, this.grid.count);
    const l = view.lines;
    if (l && l.positions.length) {
      gl.uniform3fv(this.u.offset, [0, 0, 0]);
      gl.bindBuffer(gl.ARRAY_BUFFER, this.dynLines.pos);
      gl.bufferData(gl.ARRAY_BUFFER, l.positions, gl.DYNAMIC_DRAW);
      gl.bindBuffer(gl.ARRAY_BUFFER, this.dynLines.col);
      gl.bufferData(gl.ARRAY_BUFFER, l.colors, gl.DYNAMIC_DRAW);
      gl.bindVertexArray(this.dynLines.vao);
      gl.drawArrays(gl.LINES, 0, l.positions.length / 3);
    }
    gl.bindVertexArray(null);
    gl.disable(gl.BLEND);
  }
}

// 1 m lines over ±30 m and lighter 0.1 m lines over ±4 m, on z = 0 (lifted 1 mm above the
// ground box); drawn with an offset snapped to whole metres so the grid follows the robot.
function gridLines() {
  const pos = [], col = [];
  const seg = (a, b, c) => { pos.push(...a, ...b); col.push(...c, ...c); };
  const major = [0.25, 0.26, 0.25, 0.9], minor = [0.25, 0.26, 0.25, 0.28], z = 0.001;
  for (let i = -30; i <= 30; i++) {
    seg([i, -30, z], [i, 30, z], major);
    seg([-30, i, z], [30, i, z], major);
  }
  for (let i = -40; i <= 40; i++) {
    if (i % 10 === 0) continue;
    const v = i / 10;
    seg([v, -4, z], [v, 4, z], minor);
    seg([-4, v, z], [4, v, z], minor);
  }
  return { positions: new Float32Array(pos), colors: new Float32Array(col) };
}

function normalize3(v) {
  const l = Math.hypot(...v);
  return new Float32Array(v.map((x) => x / l));
}
