// spmorph mesh viewer: WebGL, per-vertex colours, Lambert lighting, orbit and zoom.
// Written for spmorph (spmorph.viz.html); no dependencies.  It reads the JSON
// element #spmorph-data written by viewer_html and exposes window.spmorphViewer.
(function () {
  "use strict";

  const api = {
    ready: false, error: null, fields: [], field: null, frames: 0, loadMs: null,
    background: null, context: null, setField: null,
  };
  window.spmorphViewer = api;

  const $ = (id) => document.getElementById(id);

  function fail(message) {
    api.error = message;
    const box = $("message");
    box.textContent = message;
    box.hidden = false;
    console.error("spmorph viewer: " + message);
  }

  function bytes(b64) {
    const s = atob(b64);
    const n = s.length;
    const out = new Uint8Array(n);
    for (let i = 0; i < n; i++) out[i] = s.charCodeAt(i);
    return out;
  }

  // ---- 4x4 matrices, column-major --------------------------------------------------
  function perspective(fovy, aspect, near, far) {
    const f = 1 / Math.tan(fovy / 2);
    const m = new Float32Array(16);
    m[0] = f / aspect; m[5] = f;
    m[10] = (far + near) / (near - far); m[11] = -1;
    m[14] = (2 * far * near) / (near - far);
    return m;
  }

  function multiply(a, b) { // a * b
    const m = new Float32Array(16);
    for (let c = 0; c < 4; c++) {
      for (let r = 0; r < 4; r++) {
        let s = 0;
        for (let k = 0; k < 4; k++) s += a[k * 4 + r] * b[c * 4 + k];
        m[c * 4 + r] = s;
      }
    }
    return m;
  }

  function rotation(axis, angle) { // rotation about a unit axis, as a 4x4 matrix
    const [x, y, z] = axis;
    const c = Math.cos(angle), s = Math.sin(angle), t = 1 - c;
    return new Float32Array([
      t * x * x + c, t * x * y + s * z, t * x * z - s * y, 0,
      t * x * y - s * z, t * y * y + c, t * y * z + s * x, 0,
      t * x * z + s * y, t * y * z - s * x, t * z * z + c, 0,
      0, 0, 0, 1,
    ]);
  }

  function orthonormalize(m) { // keep an accumulated rotation a rotation (Gram-Schmidt on columns)
    const col = (i) => [m[i * 4], m[i * 4 + 1], m[i * 4 + 2]];
    const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    const unit = (a) => { const l = Math.hypot(a[0], a[1], a[2]) || 1; return [a[0] / l, a[1] / l, a[2] / l]; };
    const x = unit(col(0));
    let y = col(1);
    const d = dot(x, y);
    y = unit([y[0] - d * x[0], y[1] - d * x[1], y[2] - d * x[2]]);
    const z = [x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]];
    return new Float32Array([...x, 0, ...y, 0, ...z, 0, 0, 0, 0, 1]);
  }

  function upperLeft3(m) {
    return new Float32Array([m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10]]);
  }

  // ---- geometry ----------------------------------------------------------------------
  function vertexNormals(P, F) { // area-weighted sums of face normals, normalized
    const N = new Float32Array(P.length);
    for (let f = 0; f < F.length; f += 3) {
      const a = 3 * F[f], b = 3 * F[f + 1], c = 3 * F[f + 2];
      const ux = P[b] - P[a], uy = P[b + 1] - P[a + 1], uz = P[b + 2] - P[a + 2];
      const vx = P[c] - P[a], vy = P[c + 1] - P[a + 1], vz = P[c + 2] - P[a + 2];
      const nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
      for (const i of [a, b, c]) { N[i] += nx; N[i + 1] += ny; N[i + 2] += nz; }
    }
    for (let i = 0; i < N.length; i += 3) {
      const l = Math.hypot(N[i], N[i + 1], N[i + 2]);
      if (l > 0) { N[i] /= l; N[i + 1] /= l; N[i + 2] /= l; }
    }
    return N;
  }

  // ---- shaders (GLSL ES 1.00: valid under WebGL 1 and 2) ------------------------------
  const VERTEX_SHADER = `
attribute vec3 a_position;
attribute vec3 a_normal;
attribute vec3 a_color;
uniform mat4 u_mvp;
uniform mat3 u_rotation;
varying vec3 v_normal;
varying vec3 v_color;
void main() {
  v_normal = u_rotation * a_normal;
  v_color = a_color;
  gl_Position = u_mvp * vec4(a_position, 1.0);
}`;
  const FRAGMENT_SHADER = `
precision mediump float;
uniform vec3 u_light;
varying vec3 v_normal;
varying vec3 v_color;
void main() {
  float l = length(v_normal);
  vec3 n = l > 0.0 ? v_normal / l : vec3(0.0, 0.0, 1.0);
  float lambert = abs(dot(n, u_light));
  gl_FragColor = vec4(v_color * (0.28 + 0.72 * lambert), 1.0);
}`;

  function compile(gl, type, source) {
    const s = gl.createShader(type);
    gl.shaderSource(s, source);
    gl.compileShader(s);
    if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(s));
    return s;
  }

  function program(gl) {
    const p = gl.createProgram();
    gl.attachShader(p, compile(gl, gl.VERTEX_SHADER, VERTEX_SHADER));
    gl.attachShader(p, compile(gl, gl.FRAGMENT_SHADER, FRAGMENT_SHADER));
    gl.bindAttribLocation(p, 0, "a_position");
    gl.bindAttribLocation(p, 1, "a_normal");
    gl.bindAttribLocation(p, 2, "a_color");
    gl.linkProgram(p);
    if (!gl.getProgramParameter(p, gl.LINK_STATUS)) throw new Error(gl.getProgramInfoLog(p));
    return p;
  }

  function buffer(gl, target, data) {
    const b = gl.createBuffer();
    gl.bindBuffer(target, b);
    gl.bufferData(target, data, gl.STATIC_DRAW);
    return b;
  }

  // ---- the viewer ---------------------------------------------------------------------
  function start() {
    const data = JSON.parse($("spmorph-data").textContent);
    const n = data.nVertices;
    const positions = new Float32Array(bytes(data.positions).buffer);
    let faces = new Uint32Array(bytes(data.faces).buffer);
    const luts = {};
    for (const name of Object.keys(data.colormaps)) luts[name] = bytes(data.colormaps[name]);
    const bg = data.background;
    api.background = bg.slice();
    api.fields = data.fields.map((f) => f.name);

    const canvas = $("view");
    const options = { antialias: true, preserveDrawingBuffer: true, alpha: false };
    let gl = canvas.getContext("webgl2", options);
    api.context = gl ? "webgl2" : null;
    let indexType = null;
    if (gl) {
      indexType = gl.UNSIGNED_INT;
    } else {
      gl = canvas.getContext("webgl", options) || canvas.getContext("experimental-webgl", options);
      if (!gl) { fail("WebGL is not available in this browser, so the mesh cannot be drawn."); return; }
      api.context = "webgl";
      if (gl.getExtension("OES_element_index_uint")) {
        indexType = gl.UNSIGNED_INT;
      } else if (n <= 65536) {
        faces = Uint16Array.from(faces);
        indexType = gl.UNSIGNED_SHORT;
      } else {
        fail("this browser's WebGL cannot index more than 65,536 vertices; the mesh has " + n + ".");
        return;
      }
    }

    const prog = program(gl);
    gl.useProgram(prog);
    const uMvp = gl.getUniformLocation(prog, "u_mvp");
    const uRotation = gl.getUniformLocation(prog, "u_rotation");
    const uLight = gl.getUniformLocation(prog, "u_light");
    const light = [0.3, 0.4, 1.0];
    const ll = Math.hypot(...light);
    gl.uniform3f(uLight, light[0] / ll, light[1] / ll, light[2] / ll);

    buffer(gl, gl.ARRAY_BUFFER, positions);
    gl.enableVertexAttribArray(0);
    gl.vertexAttribPointer(0, 3, gl.FLOAT, false, 0, 0);
    buffer(gl, gl.ARRAY_BUFFER, vertexNormals(positions, faces));
    gl.enableVertexAttribArray(1);
    gl.vertexAttribPointer(1, 3, gl.FLOAT, false, 0, 0);
    const colorBuffer = buffer(gl, gl.ARRAY_BUFFER, new Uint8Array(3 * n));
    gl.enableVertexAttribArray(2);
    gl.vertexAttribPointer(2, 3, gl.UNSIGNED_BYTE, true, 0, 0);
    buffer(gl, gl.ELEMENT_ARRAY_BUFFER, faces);
    const nIndices = faces.length;

    gl.enable(gl.DEPTH_TEST);
    gl.clearColor(bg[0] / 255, bg[1] / 255, bg[2] / 255, 1);

    // ---- fields: vertex colours, computed once per field on first use ----
    const cache = new Map();
    function colorsOf(field) {
      if (cache.has(field.name)) return cache.get(field.name);
      const raw = bytes(field.data);
      let rgb;
      if (field.kind === "color") {
        rgb = raw;
      } else {
        const q = new Uint16Array(raw.buffer);
        const lut = luts[field.colormap];
        const scale = 255 / data.levels;
        rgb = new Uint8Array(3 * n);
        for (let i = 0; i < n; i++) {
          const k = 3 * Math.round(q[i] * scale);
          rgb[3 * i] = lut[k]; rgb[3 * i + 1] = lut[k + 1]; rgb[3 * i + 2] = lut[k + 2];
        }
      }
      cache.set(field.name, rgb);
      return rgb;
    }

    function showColorbar(field) {
      const bar = $("colorbar");
      if (field.kind !== "scalar") { bar.hidden = true; return; }
      const cb = $("cb");
      const ctx = cb.getContext("2d");
      const img = ctx.createImageData(256, 1);
      const lut = luts[field.colormap];
      for (let i = 0; i < 256; i++) {
        img.data[4 * i] = lut[3 * i]; img.data[4 * i + 1] = lut[3 * i + 1];
        img.data[4 * i + 2] = lut[3 * i + 2]; img.data[4 * i + 3] = 255;
      }
      ctx.putImageData(img, 0, 0);
      $("cb-min").textContent = field.labels[0];
      $("cb-mid").textContent = field.labels[1];
      $("cb-max").textContent = field.labels[2];
      bar.title = field.colormap + " colour ramp, " + field.labels[0] + " to " + field.labels[2];
      bar.hidden = false;
    }

    const select = $("field");
    function setField(name) {
      const field = data.fields.find((f) => f.name === name);
      if (!field) throw new Error("unknown field " + JSON.stringify(name) + "; fields: " + api.fields.join(", "));
      gl.bindBuffer(gl.ARRAY_BUFFER, colorBuffer);
      gl.bufferSubData(gl.ARRAY_BUFFER, 0, colorsOf(field));
      api.field = name;
      if (select.value !== name) select.value = name;
      $("field-name").textContent = field.kind === "color" ? name + " (colours)" : name;
      showColorbar(field);
      draw();
      return name;
    }
    api.setField = setField;
    select.addEventListener("change", () => setField(select.value));

    // ---- camera: the mesh is centred at the origin with unit radius ----
    const fovy = (35 * Math.PI) / 180;
    const home = () => multiply(rotation([1, 0, 0], -0.45), rotation([0, 1, 0], 0.35));
    let model = home();
    let distance = 1.15 / Math.sin(fovy / 2);

    function draw() {
      pending = false;
      const dpr = window.devicePixelRatio || 1;
      const w = Math.max(1, Math.round(canvas.clientWidth * dpr));
      const h = Math.max(1, Math.round(canvas.clientHeight * dpr));
      if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
      gl.viewport(0, 0, w, h);
      gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
      const view = new Float32Array([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, -distance, 1]);
      const near = Math.max(0.01, distance - 1.5), far = distance + 1.5;
      const mvp = multiply(perspective(fovy, w / h, near, far), multiply(view, model));
      gl.uniformMatrix4fv(uMvp, false, mvp);
      gl.uniformMatrix3fv(uRotation, false, upperLeft3(model));
      gl.drawElements(gl.TRIANGLES, nIndices, indexType, 0);
      api.frames += 1;
    }

    let pending = false;
    function requestDraw() {
      if (!pending) { pending = true; requestAnimationFrame(draw); }
    }

    // ---- interaction: drag rotates about the screen axis across the motion, wheel zooms ----
    let drag = null;
    canvas.addEventListener("pointerdown", (e) => {
      drag = { x: e.clientX, y: e.clientY };
      canvas.setPointerCapture(e.pointerId);
      canvas.style.cursor = "grabbing";
    });
    canvas.addEventListener("pointermove", (e) => {
      if (!drag) return;
      const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
      drag = { x: e.clientX, y: e.clientY };
      const len = Math.hypot(dx, dy);
      if (len === 0) return;
      const angle = (len / Math.max(1, Math.min(canvas.clientWidth, canvas.clientHeight))) * Math.PI;
      model = orthonormalize(multiply(rotation([dy / len, dx / len, 0], angle), model));
      requestDraw();
    });
    const release = () => { drag = null; canvas.style.cursor = "grab"; };
    canvas.addEventListener("pointerup", release);
    canvas.addEventListener("pointercancel", release);
    canvas.addEventListener("wheel", (e) => {
      e.preventDefault();
      const step = e.deltaMode === 1 ? 0.05 : 0.0015; // lines or pixels
      distance = Math.min(50, Math.max(1.05, distance * Math.exp(e.deltaY * step)));
      requestDraw();
    }, { passive: false });
    canvas.addEventListener("dblclick", () => {
      model = home();
      distance = 1.15 / Math.sin(fovy / 2);
      requestDraw();
    });
    window.addEventListener("resize", requestDraw);
    if (window.ResizeObserver) new ResizeObserver(requestDraw).observe(canvas);

    setField(api.fields[0]);
    api.loadMs = performance.now();
    api.ready = true;
  }

  try {
    start();
  } catch (err) {
    fail("the viewer failed to start: " + (err && err.message ? err.message : err));
  }
})();
