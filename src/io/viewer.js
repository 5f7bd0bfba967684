// cutfold's viewer page (docs/viewer.md): the data of one result, embedded
// in the page as JSON (arrays as base64 little-endian), drawn with three.js.
// The page records what it did in window.cutfoldViewer and in the hidden
// element #cutfold-state, which the tests read.
(function () {
  'use strict';
  const state = { kind: '', ready: false, errors: [] };
  window.cutfoldViewer = state;
  const stateElement = document.getElementById('cutfold-state');
  function publish() { stateElement.textContent = JSON.stringify(state); }
  function fail(what) { state.errors.push(String(what)); publish(); }
  window.addEventListener('error', function (e) { fail(e.message || 'error'); });
  window.addEventListener('unhandledrejection', function (e) { fail(e.reason); });
  const consoleError = console.error.bind(console);
  console.error = function () { fail(Array.prototype.join.call(arguments, ' ')); consoleError.apply(null, arguments); };
  const consoleWarn = console.warn.bind(console);
  console.warn = function () { fail(Array.prototype.join.call(arguments, ' ')); consoleWarn.apply(null, arguments); };

  const data = JSON.parse(document.getElementById('cutfold-data').textContent);
  state.kind = data.kind;
  const query = new URLSearchParams(window.location.search);

  function decode(text, Type) {
    const bytes = atob(text || '');
    const u8 = new Uint8Array(bytes.length);
    for (let i = 0; i < bytes.length; ++i) u8[i] = bytes.charCodeAt(i);
    return new Type(u8.buffer);
  }
  function el(tag, attrs, parent) {
    const e = document.createElement(tag);
    for (const k in attrs || {}) {
      if (k === 'text') e.textContent = attrs[k]; else e.setAttribute(k, attrs[k]);
    }
    if (parent) parent.appendChild(e);
    return e;
  }

  // The legend: the result's figures, as the command printed them.
  document.getElementById('title').textContent = data.title;
  const legend = document.getElementById('legend');
  for (const row of data.legend || []) {
    const tr = el('tr', {}, legend);
    el('th', { text: row[0] }, tr);
    el('td', { text: row[1] }, tr);
  }

  // ---- 3D view: a three.js scene turned with OrbitControls.
  function View3d(container) {
    const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    container.appendChild(renderer.domElement);
    const scene = new THREE.Scene();
    scene.background = new THREE.Color(0xf2f2f2);
    const camera = new THREE.PerspectiveCamera(35, 1, 0.01, 100);
    scene.add(new THREE.HemisphereLight(0xffffff, 0x707070, 0.55));
    const head = new THREE.DirectionalLight(0xffffff, 0.6);
    camera.add(head);
    scene.add(camera);
    // OrbitControls turns about camera.up as it is when made.
    if (data.camera) camera.up.fromArray(data.camera.up).normalize();
    const controls = new THREE.OrbitControls(camera, renderer.domElement);
    const view = { renderer: renderer, scene: scene, camera: camera, controls: controls };
    view.render = function () { renderer.render(scene, camera); };
    controls.addEventListener('change', view.render);
    view.resize = function () {
      const w = Math.max(container.clientWidth, 50), h = Math.max(container.clientHeight, 50);
      renderer.setSize(w, h);
      camera.aspect = w / h;
      camera.updateProjectionMatrix();
      view.render();
    };
    // Fits the camera to a box, looking as the pictures do (data.camera:
    // from the axis of least spread, the world axis nearest up pointing up).
    view.fit = function (box) {
      let centre = box.getCenter(new THREE.Vector3());
      let radius = Math.max(box.getSize(new THREE.Vector3()).length() / 2, 1e-9);
      let from = new THREE.Vector3(0, 0, 1);
      if (data.camera) {
        centre = new THREE.Vector3().fromArray(data.camera.centre);
        radius = Math.max(data.camera.radius, 1e-9);
        from = new THREE.Vector3().fromArray(data.camera.from).normalize();
      }
      camera.near = radius / 100;
      camera.far = radius * 100;
      camera.position.copy(centre).addScaledVector(from, 3.8 * radius);
      camera.updateProjectionMatrix();
      controls.target.copy(centre);
      controls.update();
    };
    window.addEventListener('resize', view.resize);
    return view;
  }

  // A triangle soup geometry: corner k of triangle t at P[F[3t + k]], with
  // uv UV[FUV[3t + k]] when given; flat normals.
  function soup(P, F, UV, FUV) {
    const n = F.length / 3;
    const pos = new Float32Array(9 * n);
    for (let c = 0; c < 3 * n; ++c) for (let k = 0; k < 3; ++k) pos[3 * c + k] = P[3 * F[c] + k];
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
    if (UV) {
      const uv = new Float32Array(6 * n);
      for (let c = 0; c < 3 * n; ++c) for (let k = 0; k < 2; ++k) uv[2 * c + k] = UV[2 * FUV[c] + k];
      g.setAttribute('uv', new THREE.BufferAttribute(uv, 2));
    }
    g.computeVertexNormals();
    g.computeBoundingBox();
    return g;
  }

  // One highlighted triangle drawn over a mesh.
  function Highlight(view, colour) {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(9), 3));
    const m = new THREE.Mesh(g, new THREE.MeshBasicMaterial({
      color: colour, side: THREE.DoubleSide, polygonOffset: true, polygonOffsetFactor: -4, polygonOffsetUnits: -4 }));
    m.visible = false;
    view.scene.add(m);
    return {
      visible: function () { return m.visible; },
      show: function (positions, t) {
        if (t < 0) { m.visible = false; return; }
        const a = g.attributes.position.array;
        for (let i = 0; i < 9; ++i) a[i] = positions[9 * t + i];
        g.attributes.position.needsUpdate = true;
        g.computeBoundingSphere();
        m.visible = true;
      }
    };
  }

  // ---- 2D view: a uv layout on a canvas, zoomed with the wheel, moved by
  // dragging; triangles found under the pointer through a uniform grid.
  function View2d(container, UV, T, colour) {
    const canvas = el('canvas', {}, container);
    const ctx = canvas.getContext('2d');
    const n = T.length / 3;
    let lo = [Infinity, Infinity], hi = [-Infinity, -Infinity];
    for (let i = 0; i < UV.length / 2; ++i)
      for (let k = 0; k < 2; ++k) { lo[k] = Math.min(lo[k], UV[2 * i + k]); hi[k] = Math.max(hi[k], UV[2 * i + k]); }
    if (data.square) { lo = [Math.min(lo[0], 0), Math.min(lo[1], 0)]; hi = [Math.max(hi[0], 1), Math.max(hi[1], 1)]; }
    const view = { scale: 1, x: 0, y: 0, marked: -1, image: null, onhover: null, marks: [], canvas: canvas };
    const G = 64, grid = [];
    for (let i = 0; i < G * G; ++i) grid.push([]);
    const span = [Math.max(hi[0] - lo[0], 1e-12), Math.max(hi[1] - lo[1], 1e-12)];
    function cell(u, k) { return Math.min(G - 1, Math.max(0, Math.floor((u - lo[k]) / span[k] * G))); }
    for (let t = 0; t < n; ++t) {
      let a = [Infinity, Infinity], b = [-Infinity, -Infinity];
      for (let c = 0; c < 3; ++c) for (let k = 0; k < 2; ++k) {
        const u = UV[2 * T[3 * t + c] + k];
        a[k] = Math.min(a[k], u); b[k] = Math.max(b[k], u);
      }
      for (let i = cell(a[0], 0); i <= cell(b[0], 0); ++i)
        for (let j = cell(a[1], 1); j <= cell(b[1], 1); ++j) grid[j * G + i].push(t);
    }
    function toScreen(u, v) { return [view.x + u * view.scale, view.y - v * view.scale]; }
    function toUv(x, y) { return [(x - view.x) / view.scale, (view.y - y) / view.scale]; }
    view.fitTo = function (a, b) {
      const w = canvas.width, h = canvas.height;
      const su = Math.max(b[0] - a[0], 1e-12), sv = Math.max(b[1] - a[1], 1e-12);
      view.scale = 0.9 * Math.min(w / su, h / sv);
      view.x = w / 2 - view.scale * (a[0] + b[0]) / 2;
      view.y = h / 2 + view.scale * (a[1] + b[1]) / 2;
      view.draw();
    };
    view.fitAll = function () { view.fitTo(lo, hi); };
    // The layout is drawn once per view change into `base`; the pointer's
    // face is drawn over a copy of it (so hovering costs one triangle).
    const base = document.createElement('canvas');
    const bctx = base.getContext('2d');
    let g = bctx;
    function path(t) {
      g.beginPath();
      for (let c = 0; c < 3; ++c) {
        const s = toScreen(UV[2 * T[3 * t + c]], UV[2 * T[3 * t + c] + 1]);
        if (c === 0) g.moveTo(s[0], s[1]); else g.lineTo(s[0], s[1]);
      }
      g.closePath();
    }
    view.draw = function () {
      base.width = canvas.width;
      base.height = canvas.height;
      g = bctx;
      g.fillStyle = '#ffffff';
      g.fillRect(0, 0, base.width, base.height);
      if (view.image) {
        const a = toScreen(0, 1);
        g.drawImage(view.image, a[0], a[1], view.scale, view.scale);
      }
      g.strokeStyle = '#888888';
      const s0 = toScreen(0, 1);
      g.strokeRect(s0[0], s0[1], view.scale, view.scale);
      g.lineWidth = 0.5;
      for (let t = 0; t < n; ++t) {
        path(t);
        if (colour) {
          g.fillStyle = 'rgb(' + colour[3 * t] + ',' + colour[3 * t + 1] + ',' + colour[3 * t + 2] + ')';
          g.fill();
        }
        g.strokeStyle = view.image ? 'rgba(0,0,0,0.35)' : 'rgba(40,40,60,0.5)';
        g.stroke();
      }
      for (const m of view.marks) ring(m, '#d01010', 5);
      view.compose();
    };
    view.compose = function () {
      ctx.drawImage(base, 0, 0);
      g = ctx;
      if (view.marked >= 0) {
        path(view.marked);
        g.fillStyle = 'rgba(255,40,40,0.85)';
        g.fill();
        ring(view.marked, '#ff0000', 8);
      }
      g = bctx;
    };
    function ring(t, style, r) {
      let u = 0, v = 0;
      for (let c = 0; c < 3; ++c) { u += UV[2 * T[3 * t + c]] / 3; v += UV[2 * T[3 * t + c] + 1] / 3; }
      const s = toScreen(u, v);
      g.beginPath();
      g.arc(s[0], s[1], r, 0, 2 * Math.PI);
      g.strokeStyle = style;
      g.lineWidth = 1.5;
      g.stroke();
      g.lineWidth = 0.5;
    }
    view.triangleAt = function (u, v) {
      if (u < lo[0] || u > hi[0] || v < lo[1] || v > hi[1]) return -1;
      for (const t of grid[cell(v, 1) * G + cell(u, 0)]) {
        const p = [0, 1, 2].map(function (c) { return [UV[2 * T[3 * t + c]], UV[2 * T[3 * t + c] + 1]]; });
        const d = [0, 1, 2].map(function (c) {
          const a = p[c], b = p[(c + 1) % 3];
          return (b[0] - a[0]) * (v - a[1]) - (b[1] - a[1]) * (u - a[0]);
        });
        if ((d[0] >= 0 && d[1] >= 0 && d[2] >= 0) || (d[0] <= 0 && d[1] <= 0 && d[2] <= 0)) return t;
      }
      return -1;
    };
    view.mark = function (t) { if (t !== view.marked) { view.marked = t; view.compose(); } };
    view.resize = function () {
      canvas.width = Math.max(container.clientWidth, 50);
      canvas.height = Math.max(container.clientHeight, 50);
      view.fitAll();
    };
    let drag = null;
    canvas.addEventListener('mousedown', function (e) { drag = [e.offsetX, e.offsetY]; });
    window.addEventListener('mouseup', function () { drag = null; });
    canvas.addEventListener('mousemove', function (e) {
      if (drag) {
        view.x += e.offsetX - drag[0]; view.y += e.offsetY - drag[1];
        drag = [e.offsetX, e.offsetY];
        view.draw();
        return;
      }
      const uv = toUv(e.offsetX, e.offsetY);
      const t = view.triangleAt(uv[0], uv[1]);
      view.mark(t);
      if (view.onhover) view.onhover(t);
    });
    canvas.addEventListener('wheel', function (e) {
      e.preventDefault();
      const f = Math.exp(-e.deltaY * 0.0015);
      view.x = e.offsetX - (e.offsetX - view.x) * f;
      view.y = e.offsetY - (e.offsetY - view.y) * f;
      view.scale *= f;
      view.draw();
    }, { passive: false });
    window.addEventListener('resize', view.resize);
    return view;
  }

  function box3(P) {
    const b = new THREE.Box3();
    const v = new THREE.Vector3();
    for (let i = 0; i < P.length; i += 3) b.expandByPoint(v.set(P[i], P[i + 1], P[i + 2]));
    return b;
  }
  function marker(view, at, radius, colour) {
    const m = new THREE.Mesh(new THREE.SphereGeometry(radius, 16, 12), new THREE.MeshLambertMaterial({ color: colour }));
    m.position.set(at[0], at[1], at[2]);
    view.scene.add(m);
    return m;
  }
  function toggle(label, on, change) {
    const controls = document.getElementById('controls');
    const l = el('label', {}, controls);
    const c = el('input', { type: 'checkbox' }, l);
    c.checked = on;
    l.appendChild(document.createTextNode(' ' + label));
    c.addEventListener('change', function () { change(c.checked); });
    return c;
  }
  function finish(views) {
    function resizeAll() { for (const v of views) v.resize(); }
    resizeAll();
    state.ready = true;
    publish();
  }

  // ---- texture: the model with its texture, beside its uv layout.
  function texturePage() {
    const P = decode(data.positions, Float32Array), F = decode(data.faces, Uint32Array);
    const UV = decode(data.uv, Float32Array), FUV = decode(data.uv_faces, Uint32Array);
    const v3 = View3d(document.getElementById('view3d'));
    const g = soup(P, F, UV, FUV);
    const image = new Image();
    const texture = new THREE.Texture(image);
    texture.wrapS = texture.wrapT = THREE.RepeatWrapping;
    const mesh = new THREE.Mesh(g, new THREE.MeshLambertMaterial({ map: texture, side: THREE.DoubleSide }));
    v3.scene.add(mesh);
    v3.fit(g.boundingBox);
    const v2 = View2d(document.getElementById('view2d'), UV, FUV, null);
    v2.marks = data.fault_triangles || [];
    const hi = Highlight(v3, 0xff2020);
    const pos = g.attributes.position.array;
    const ray = new THREE.Raycaster();
    // One pick per frame, however fast the pointer moves (a pick tests
    // every face).
    let pointer = null;
    v3.renderer.domElement.addEventListener('mousemove', function (e) {
      const first = pointer === null;
      pointer = e;
      if (!first) return;
      requestAnimationFrame(function () {
        const r = v3.renderer.domElement.getBoundingClientRect();
        ray.setFromCamera(new THREE.Vector2((pointer.clientX - r.left) / r.width * 2 - 1,
          -(pointer.clientY - r.top) / r.height * 2 + 1), v3.camera);
        pointer = null;
        const hit = ray.intersectObject(mesh)[0];
        const t = hit ? hit.faceIndex : -1;
        hi.show(pos, t);
        v2.mark(t);
        v3.render();
      });
    });
    v2.onhover = function (t) { hi.show(pos, t); v3.render(); };
    state.faces = F.length / 3;
    image.onload = function () {
      texture.needsUpdate = true;
      v2.image = image;
      v2.draw();
      v3.render();
      state.texture_loaded = true;
      publish();
    };
    image.src = 'data:image/png;base64,' + data.texture_png;
    finish([v3, v2]);
    if (query.has('selftest')) {
      // As a user would: the pointer over the middle of the uv layout.
      const c = v2.canvas;
      c.dispatchEvent(new MouseEvent('mousemove', { clientX: c.getBoundingClientRect().left + c.width / 2,
        clientY: c.getBoundingClientRect().top + c.height / 2 }));
      state.selftest = { hovered: v2.marked, highlighted_3d: hi.visible() };
      publish();
    }
  }

  // ---- certify: the uv layout, every fault marked, a list to zoom to each.
  function certifyPage() {
    const UV = decode(data.uv, Float32Array), T = decode(data.triangles, Uint32Array);
    const colour = decode(data.colours, Uint8Array);
    const v2 = View2d(document.getElementById('view2d'), UV, T, colour);
    v2.marks = data.fault_triangles || [];
    const list = document.getElementById('faults');
    state.faults = data.faults.length;
    data.faults.forEach(function (f, i) {
      const item = el('li', { text: f.text, 'data-fault': i }, list);
      item.addEventListener('click', function () {
        let a = [Infinity, Infinity], b = [-Infinity, -Infinity];
        for (const t of f.triangles)
          for (let c = 0; c < 3; ++c) for (let k = 0; k < 2; ++k) {
            const u = UV[2 * T[3 * t + c] + k];
            a[k] = Math.min(a[k], u); b[k] = Math.max(b[k], u);
          }
        const pad = Math.max(b[0] - a[0], b[1] - a[1]) * 2 + 1e-9;
        v2.fitTo([a[0] - pad, a[1] - pad], [b[0] + pad, b[1] + pad]);
        v2.mark(f.triangles[0]);
        state.zoomed_to = i;
        state.zoom_scale = v2.scale;
        publish();
      });
    });
    finish([v2]);
    if (query.has('selftest') && list.firstChild) {
      const before = v2.scale;
      list.firstChild.click();
      state.selftest = { zoomed_to: state.zoomed_to, zoomed_in: v2.scale > before };
      publish();
    }
  }

  // ---- patch: the object, the control net and the patch surface.
  function patchPage() {
    const v3 = View3d(document.getElementById('view3d'));
    const object = new THREE.Mesh(soup(decode(data.positions, Float32Array), decode(data.faces, Uint32Array)),
      new THREE.MeshLambertMaterial({ color: 0xb8c4d6, side: THREE.DoubleSide }));
    const patch = new THREE.Mesh(soup(decode(data.patch_positions, Float32Array), decode(data.patch_faces, Uint32Array)),
      new THREE.MeshLambertMaterial({ color: 0xe8a040, side: THREE.DoubleSide, transparent: true, opacity: 0.85 }));
    const N = data.grid, net = decode(data.net, Float32Array);
    const lines = [];
    for (let i = 0; i < N; ++i) for (let j = 0; j < N; ++j) {
      const a = i * N + j;
      if (j + 1 < N) lines.push(a, a + 1);
      if (i + 1 < N) lines.push(a, a + N);
    }
    const lp = new Float32Array(3 * lines.length);
    lines.forEach(function (p, k) { for (let c = 0; c < 3; ++c) lp[3 * k + c] = net[3 * p + c]; });
    const ng = new THREE.BufferGeometry();
    ng.setAttribute('position', new THREE.BufferAttribute(lp, 3));
    const netLines = new THREE.LineSegments(ng, new THREE.LineBasicMaterial({ color: 0x203080 }));
    v3.scene.add(object, patch, netLines);
    object.geometry.computeBoundingBox();
    v3.fit(object.geometry.boundingBox);
    const size = object.geometry.boundingBox.getSize(new THREE.Vector3()).length();
    const worst = marker(v3, data.worst, size / 80, 0xff0000);
    toggle('object', true, function (on) { object.visible = on; v3.render(); });
    toggle('control net', true, function (on) { netLines.visible = on; v3.render(); });
    toggle('patch surface', true, function (on) { patch.visible = on; v3.render(); });
    toggle('worst Hausdorff point', true, function (on) { worst.visible = on; v3.render(); });
    if (query.has('selftest')) {
      // As a user would: the patch surface toggled off.
      const boxes = document.querySelectorAll('#controls input');
      boxes[2].click();
      state.selftest = { patch_visible: patch.visible, object_visible: object.visible };
      publish();
    }
    finish([v3]);
  }

  // ---- morph: a slider from A to B, the normals interpolated either way.
  function morphPage() {
    const v3 = View3d(document.getElementById('view3d'));
    const A = decode(data.positions_a, Float32Array), B = decode(data.positions_b, Float32Array);
    const T = decode(data.triangles, Uint32Array);
    const times = data.normal_times;
    const normals = {};
    for (const mode in data.normals) normals[mode] = data.normals[mode].map(function (s) { return decode(s, Float32Array); });
    const g = new THREE.BufferGeometry();
    const pos = new Float32Array(A.length), nor = new Float32Array(A.length);
    g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
    g.setAttribute('normal', new THREE.BufferAttribute(nor, 3));
    g.setIndex(new THREE.BufferAttribute(T, 1));
    const mesh = new THREE.Mesh(g, new THREE.MeshLambertMaterial({ color: 0xd0d0d8, side: THREE.DoubleSide }));
    v3.scene.add(mesh);
    const both = box3(A).union(box3(B));
    v3.fit(both);
    const size = both.getSize(new THREE.Vector3()).length();
    const marks = (data.landmarks || []).map(function () { return marker(v3, [0, 0, 0], size / 120, 0xe02020); });
    const slider = document.getElementById('slider');
    const modes = document.getElementById('modes');
    let mode = data.normal_mode;
    for (const m in normals) {
      const l = el('label', {}, modes);
      const r = el('input', { type: 'radio', name: 'normals', value: m }, l);
      r.checked = m === mode;
      l.appendChild(document.createTextNode(' normals: ' + m + ' '));
      r.addEventListener('change', function () { mode = m; set(Number(slider.value)); });
    }
    function set(t) {
      for (let i = 0; i < A.length; ++i) pos[i] = (1 - t) * A[i] + t * B[i];
      let k = 0;
      while (k + 2 < times.length && t > times[k + 1]) ++k;
      const s = Math.min(1, Math.max(0, (t - times[k]) / (times[k + 1] - times[k])));
      const n0 = normals[mode][k], n1 = normals[mode][k + 1];
      for (let i = 0; i < nor.length; ++i) nor[i] = (1 - s) * n0[i] + s * n1[i];
      g.attributes.position.needsUpdate = true;
      g.attributes.normal.needsUpdate = true;
      g.computeBoundingSphere();
      (data.landmarks || []).forEach(function (l, i) {
        marks[i].position.set((1 - t) * l[0] + t * l[3], (1 - t) * l[1] + t * l[4], (1 - t) * l[2] + t * l[5]);
      });
      document.getElementById('t').textContent = 't = ' + t.toFixed(3);
      state.t = t;
      state.mode = mode;
      state.sample = Array.from(pos.slice(0, 30));
      v3.render();
      publish();
    }
    slider.addEventListener('input', function () { set(Number(slider.value)); });
    const start = Number(query.get('t'));  // ?t=0.5: the page opens at that frame
    slider.value = String(start > 0 && start <= 1 ? start : 0);
    set(Number(slider.value));
    finish([v3]);
    if (query.has('selftest')) {
      // As a user would: the slider moved to the middle.
      const before = Array.from(pos);
      slider.value = '0.5';
      slider.dispatchEvent(new Event('input'));
      let moved = 0;
      for (let i = 0; i < pos.length; ++i) moved = Math.max(moved, Math.abs(pos[i] - before[i]));
      state.selftest = { t: 0.5, largest_move: moved };
      publish();
    }
  }

  try {
    ({ texture: texturePage, certify: certifyPage, patch: patchPage, morph: morphPage })[data.kind]();
  } catch (e) {
    fail(e && e.stack ? e.stack : e);
  }
})();
