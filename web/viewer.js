// The 3D view: one InstancedMesh of spheres (one instance per marker), OrbitControls, a floor grid and axes that
// follow the file's up axis. Filled samples are drawn in their own colour; still-missing markers are hidden
// (instance scale 0). An optional trail shows the selected marker's path around the current frame.
//
// Coordinates come in the trial's units (points[(f * markers + m) * 3 + axis]); the view works in metres.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

export const UNIT_TO_M = { mm: 0.001, cm: 0.01, m: 1 };
const TRAIL_FRAMES = 120;       // frames before and after the current one

// Guesses the vertical axis ('z' or 'y'; x is never up in practice). First the floor: markers never go below it,
// so along the vertical the lowest values (1st percentile) lie near 0 while something stands well above it; along a
// horizontal axis the lab's origin is usually mid-volume and values go far negative. When that does not decide
// (both or neither look like a floor), the spread of markers within a frame does: a standing or moving person is
// taller (about 1.7 m) than wide (about 0.5 m). `mmPerUnit` converts the trial's units to mm.
export function guessUpAxis(points, frames, markers, mmPerUnit = 1) {
  const n = frames * markers;
  const stride = Math.max(1, Math.floor(n / 50000));
  const values = [[], [], []];
  for (let i = 0; i < n; i += stride) {
    if (Number.isNaN(points[i * 3])) continue;
    for (let a = 0; a < 3; a++) values[a].push(points[i * 3 + a] * mmPerUnit);
  }
  const pct = (v, q) => { const s = [...v].sort((x, y) => x - y); return s[Math.min(s.length - 1, Math.floor(q * s.length))]; };
  const floorLike = (a) => values[a].length > 0 && pct(values[a], 0.01) > -60 && pct(values[a], 0.01) < 150 && pct(values[a], 0.99) > 300;
  const fy = floorLike(1), fz = floorLike(2);
  if (fy !== fz) return fy ? 'y' : 'z';

  const spreads = [[], [], []];
  const step = Math.max(1, Math.floor(frames / 200));
  for (let f = 0; f < frames; f += step) {
    const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    let k = 0;
    for (let m = 0; m < markers; m++) {
      const i = (f * markers + m) * 3;
      if (Number.isNaN(points[i])) continue;
      k++;
      for (let a = 0; a < 3; a++) { const v = points[i + a]; if (v < lo[a]) lo[a] = v; if (v > hi[a]) hi[a] = v; }
    }
    if (k >= 3) for (let a = 0; a < 3; a++) spreads[a].push(hi[a] - lo[a]);
  }
  const median = (v) => (v.length ? pct(v, 0.5) : 0);
  return median(spreads[1]) > median(spreads[2]) * 1.15 ? 'y' : 'z';
}

// A floor grid of `size` metres with `cell`-metre squares, made of cell-long segments rather than lines across the
// whole floor: software WebGL (SwiftShader) drops lines that reach far behind the camera, so long lines vanish.
function floorGrid(size, cell, centreColour, lineColour) {
  const n = Math.round(size / cell), half = size / 2;
  const pos = [], col = [];
  const c1 = new THREE.Color(centreColour), c2 = new THREE.Color(lineColour);
  for (let i = 0; i <= n; i++) {
    const u = -half + i * cell;
    const c = i === n / 2 ? c1 : c2;
    for (let j = 0; j < n; j++) {
      const a = -half + j * cell, b = a + cell;
      pos.push(u, 0, a, u, 0, b, a, 0, u, b, 0, u);
      for (let k = 0; k < 4; k++) col.push(c.r, c.g, c.b);
    }
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(pos, 3));
  g.setAttribute('color', new THREE.Float32BufferAttribute(col, 3));
  return new THREE.LineSegments(g, new THREE.LineBasicMaterial({ vertexColors: true }));
}

// True when WebGL is rendered on the CPU (no GPU, or a blocked driver).
function softwareWebGL() {
  try {
    const gl = document.createElement('canvas').getContext('webgl2') || document.createElement('canvas').getContext('webgl');
    if (!gl) return false;
    const dbg = gl.getExtension('WEBGL_debug_renderer_info');
    const name = dbg ? String(gl.getParameter(dbg.UNMASKED_RENDERER_WEBGL)) : '';
    gl.getExtension('WEBGL_lose_context')?.loseContext();
    return /SwiftShader|llvmpipe|softpipe|Software/i.test(name);
  } catch {
    return false;
  }
}

// Keeps a renderer and its perspective camera the size of their container (a ResizeObserver, which also fires once
// when observing starts), calling `resized` after each change, to schedule a render. The lesson's scene uses it too.
export function followContainerSize(container, renderer, camera, resized) {
  new ResizeObserver(() => {
    const w = container.clientWidth || 1, h = container.clientHeight || 1;
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    resized();
  }).observe(container);
}

export function createViewer(container, colours) {
  let renderer;
  try {
    // Multisampling is cheap on a GPU but costs software rendering (SwiftShader, llvmpipe) most of its frame time.
    renderer = new THREE.WebGLRenderer({ antialias: !softwareWebGL(), powerPreference: 'high-performance' });
  } catch (e) {
    return { ok: false, error: e };
  }
  renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
  container.replaceChildren(renderer.domElement);

  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x20262e);
  const camera = new THREE.PerspectiveCamera(45, 1, 0.01, 200);
  camera.position.set(3, 2, 4);
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.enableDamping = false;
  controls.addEventListener('change', () => requestRender());

  scene.add(new THREE.HemisphereLight(0xffffff, 0x404050, 2.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.4);
  sun.position.set(3, 6, 2);
  scene.add(sun);

  const grid = floorGrid(24, 0.5, 0x9aa6b4, 0x56616e);   // 0.5 m squares over 24 m × 24 m
  scene.add(grid);
  const axes = new THREE.AxesHelper(0.5);   // red X, green Y, blue Z of the file's frame (inside dataGroup)

  // The file's coordinates live in dataGroup; its rotation maps the file's up axis to three.js's +Y.
  const dataGroup = new THREE.Group();
  scene.add(dataGroup);
  dataGroup.add(axes);

  const colour = {
    measured: new THREE.Color(colours.measured), filled: new THREE.Color(colours.filled),
    selected: new THREE.Color(colours.selected),
  };

  let mesh = null, trail = null, trailGeom = null;
  let trial = null;        // {points, states, frames, markers, scale}
  let frame = 0, selected = -1, showTrail = false, upAxis = 'z', follow = true;
  let lastCentre = null;   // world position the camera followed at the last frame
  let pending = false;
  const stats = { renders: 0, lastRenderMs: 0 };
  const raycaster = new THREE.Raycaster();

  function requestRender() {
    if (pending) return;
    pending = true;
    requestAnimationFrame(() => { pending = false; render(); });
  }

  function render() {
    const t0 = performance.now();
    renderer.render(scene, camera);
    stats.lastRenderMs = performance.now() - t0;
    stats.renders++;
  }

  followContainerSize(container, renderer, camera, requestRender);

  function applyUpAxis() {
    dataGroup.rotation.set(upAxis === 'z' ? -Math.PI / 2 : 0, 0, 0);
    dataGroup.updateMatrixWorld(true);
  }

  // Points the camera at the body in the current frame (a walk can cover many metres: framing the whole trial
  // would make markers specks) from a distance that shows it whole; the grid is centred under it.
  function frameCamera() {
    if (!trial) return;
    const { points, markers } = trial;
    const box = new THREE.Box3();
    const v = new THREE.Vector3();
    const add = (f) => {
      for (let m = 0; m < markers; m++) {
        const i = (f * markers + m) * 3;
        if (Number.isNaN(points[i])) continue;
        v.set(points[i], points[i + 1], points[i + 2]).multiplyScalar(trial.scale).applyMatrix4(dataGroup.matrixWorld);
        box.expandByPoint(v);
      }
    };
    add(frame);
    for (let f = 0; box.isEmpty() && f < trial.frames; f += Math.max(1, Math.floor(trial.frames / 50))) add(f);
    if (box.isEmpty()) box.set(new THREE.Vector3(-1, 0, -1), new THREE.Vector3(1, 2, 1));
    const centre = box.getCenter(new THREE.Vector3());
    const size = box.getSize(new THREE.Vector3());
    const radius = Math.max(0.8, size.length() / 2);
    grid.position.set(centre.x, Math.min(0, box.min.y), centre.z);
    controls.target.copy(centre);
    lastCentre = null;
    camera.position.set(centre.x + radius * 1.6, centre.y + radius * 0.7, centre.z + radius * 2.6);
    camera.near = radius / 200;
    camera.far = radius * 200;
    camera.updateProjectionMatrix();
    controls.update();
    requestRender();
  }

  function setTrial(t) {
    if (mesh) { dataGroup.remove(mesh); mesh.geometry.dispose(); mesh.material.dispose(); mesh = null; }
    if (trail) { dataGroup.remove(trail); trailGeom.dispose(); trail.material.dispose(); trail = null; }
    if (!t) { trial = null; requestRender(); return; }
    const scale = UNIT_TO_M[t.units] ?? 0.001;
    trial = { ...t, scale };
    const geom = new THREE.SphereGeometry(0.018 / scale, 12, 8);   // 18 mm, in the file's units
    const mat = new THREE.MeshStandardMaterial({ roughness: 0.5, metalness: 0.0 });
    mesh = new THREE.InstancedMesh(geom, mat, Math.max(1, t.markers));
    mesh.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
    mesh.setColorAt(0, colour.measured);
    mesh.instanceColor.setUsage(THREE.DynamicDrawUsage);
    mesh.frustumCulled = false;
    mesh.scale.setScalar(scale);
    dataGroup.add(mesh);
    trailGeom = new THREE.BufferGeometry();
    trailGeom.setAttribute('position', new THREE.BufferAttribute(new Float32Array((2 * TRAIL_FRAMES + 1) * 2 * 3), 3));
    trailGeom.setAttribute('color', new THREE.BufferAttribute(new Float32Array((2 * TRAIL_FRAMES + 1) * 2 * 3), 3));
    trail = new THREE.LineSegments(trailGeom, new THREE.LineBasicMaterial({ vertexColors: true }));
    trail.frustumCulled = false;
    trail.scale.setScalar(scale);
    dataGroup.add(trail);
    applyUpAxis();
    frame = Math.min(frame, t.frames - 1);
    update();
    frameCamera();
  }

  // Replaces the arrays (after a fill or undo) without moving the camera.
  function setData(points, states) {
    if (!trial) return;
    trial.points = points;
    trial.states = states;
    update();
  }

  function update() {
    if (!trial || !mesh) return;
    const { points, states, markers } = trial;
    const m16 = mesh.instanceMatrix.array;
    const col = mesh.instanceColor.array;
    const base = frame * markers;
    let cx = 0, cy = 0, cz = 0, nv = 0;
    for (let m = 0; m < markers; m++) {
      const i = (base + m) * 3, o = m * 16;
      const st = states[base + m];
      const x = points[i];
      const visible = st !== 1 && !Number.isNaN(x);
      const s = visible ? (m === selected ? 1.7 : 1) : 0;
      if (visible) { cx += x; cy += points[i + 1]; cz += points[i + 2]; nv++; }
      m16[o] = s; m16[o + 1] = 0; m16[o + 2] = 0; m16[o + 3] = 0;
      m16[o + 4] = 0; m16[o + 5] = s; m16[o + 6] = 0; m16[o + 7] = 0;
      m16[o + 8] = 0; m16[o + 9] = 0; m16[o + 10] = s; m16[o + 11] = 0;
      m16[o + 12] = visible ? x : 0; m16[o + 13] = visible ? points[i + 1] : 0; m16[o + 14] = visible ? points[i + 2] : 0; m16[o + 15] = 1;
      const c = m === selected ? colour.selected : st === 2 ? colour.filled : colour.measured;
      col[m * 3] = c.r; col[m * 3 + 1] = c.g; col[m * 3 + 2] = c.b;
    }
    if (follow) followBody(cx / Math.max(1, nv), cy / Math.max(1, nv), cz / Math.max(1, nv), nv);
    mesh.count = markers;
    mesh.instanceMatrix.needsUpdate = true;
    mesh.instanceColor.needsUpdate = true;
    updateTrail();
    requestRender();
  }

  // Moves camera and target by how far the body's centre moved since the last frame (the orbit the user chose
  // is kept), so a walk across the room stays in view.
  const followTmp = new THREE.Vector3();
  function followBody(x, y, z, n) {
    if (n === 0) return;
    followTmp.set(x, y, z).multiplyScalar(trial.scale).applyMatrix4(dataGroup.matrixWorld);
    if (lastCentre) {
      const dx = followTmp.x - lastCentre.x, dz = followTmp.z - lastCentre.z;
      camera.position.x += dx; camera.position.z += dz;
      controls.target.x += dx; controls.target.z += dz;
      grid.position.x = Math.round(controls.target.x); grid.position.z = Math.round(controls.target.z);
      controls.update();
    }
    lastCentre = followTmp.clone();
  }

  function updateTrail() {
    if (!trail) return;
    let n = 0;
    if (showTrail && selected >= 0 && trial) {
      const { points, states, markers, frames } = trial;
      const pos = trailGeom.attributes.position.array, cols = trailGeom.attributes.color.array;
      const lo = Math.max(0, frame - TRAIL_FRAMES), hi = Math.min(frames - 1, frame + TRAIL_FRAMES);
      for (let f = lo; f < hi; f++) {
        const a = (f * markers + selected), b = ((f + 1) * markers + selected);
        if (states[a] === 1 || states[b] === 1 || Number.isNaN(points[a * 3]) || Number.isNaN(points[b * 3])) continue;
        const c = states[a] === 2 || states[b] === 2 ? colour.filled : colour.selected;
        const fade = 1 - Math.abs(f - frame) / (TRAIL_FRAMES + 1);
        for (const [k, s] of [[0, a], [1, b]]) {
          const o = (n * 2 + k) * 3;
          pos[o] = points[s * 3]; pos[o + 1] = points[s * 3 + 1]; pos[o + 2] = points[s * 3 + 2];
          cols[o] = c.r * fade; cols[o + 1] = c.g * fade; cols[o + 2] = c.b * fade;
        }
        n++;
      }
      trailGeom.attributes.position.needsUpdate = true;
      trailGeom.attributes.color.needsUpdate = true;
    }
    trailGeom.setDrawRange(0, n * 2);
  }

  // Click (without dragging) on a marker selects it.
  let downAt = null;
  renderer.domElement.addEventListener('pointerdown', (e) => { downAt = [e.clientX, e.clientY]; });
  renderer.domElement.addEventListener('pointerup', (e) => {
    if (!downAt || !mesh || !api.onPick) return;
    const moved = Math.hypot(e.clientX - downAt[0], e.clientY - downAt[1]);
    downAt = null;
    if (moved > 4) return;
    const r = renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(((e.clientX - r.left) / r.width) * 2 - 1, -((e.clientY - r.top) / r.height) * 2 + 1);
    raycaster.setFromCamera(ndc, camera);
    const hit = raycaster.intersectObject(mesh, false)[0];
    if (hit && hit.instanceId !== undefined) api.onPick(hit.instanceId);
  });

  const api = {
    ok: true,
    renderer,
    stats,
    onPick: null,
    setTrial,
    setData,
    setFrame(f) { frame = f; update(); },
    setSelected(m) { selected = m; update(); },
    setTrail(on) { showTrail = on; update(); },
    setFollow(on) { follow = on; lastCentre = null; update(); },
    setUpAxis(a) { upAxis = a; applyUpAxis(); frameCamera(); },
    get upAxis() { return upAxis; },
    resetView: frameCamera,
    get camera() { return { position: camera.position.toArray(), target: controls.target.toArray(), grid: grid.position.toArray(), up: camera.up.toArray() }; },
    renderNow: render,
    info() {
      const gl = renderer.getContext();
      const dbg = gl.getExtension('WEBGL_debug_renderer_info');
      return { renderer: dbg ? gl.getParameter(dbg.UNMASKED_RENDERER_WEBGL) : 'unknown', visible: mesh ? countVisible() : 0 };
    },
  };
  function countVisible() {
    let n = 0;
    const m16 = mesh.instanceMatrix.array;
    for (let m = 0; m < mesh.count; m++) if (m16[m * 16] > 0) n++;
    return n;
  }
  return api;
}
