// The 3D view: one InstancedMesh of spheres (one instance per marker), the body's links (core's bones.h, sent
// with the trial) as line segments, OrbitControls, a floor grid the size of the capture volume and axes that
// follow the up axis (core's guess, or the user's). Filled samples are drawn in their own colour; still-missing
// markers are hidden (instance scale 0), and so are their links; a link with a filled end whose length is
// farther from its usual length than its tolerance is drawn in the warning colour. The camera fits the body at
// load and follows it, smoothly, during playback. An optional trail shows the selected marker's path around the
// current frame.
//
// Coordinates come in the trial's units (points[(f * markers + m) * 3 + axis]); the view works in metres.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

export const UNIT_TO_M = { mm: 0.001, cm: 0.01, m: 1 };
const TRAIL_FRAMES = 120;       // frames before and after the current one

const FOLLOW_RATE = 0.15;        // share of the way to the body's centre the camera moves per frame shown
const FOLLOW_SNAP_M = 1.5;      // a jump farther than this (scrubbing) is followed at once

// Turns `group` so that the file's up axis ('x', 'y' or 'z') is three.js's +Y (right-handed: Z up → -90° about
// X, X up → +90° about Z). The lesson's scene uses it too.
export function applyUpAxis(group, upAxis) {
  group.rotation.set(upAxis === 'z' ? -Math.PI / 2 : 0, 0, upAxis === 'x' ? Math.PI / 2 : 0);
  group.updateMatrixWorld(true);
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

  let grid = null;   // floorGrid over the capture volume (placeGrid)
  const axes = new THREE.AxesHelper(0.5);   // red X, green Y, blue Z of the file's frame (inside dataGroup)

  // The file's coordinates live in dataGroup; its rotation maps the file's up axis to three.js's +Y.
  const dataGroup = new THREE.Group();
  scene.add(dataGroup);
  dataGroup.add(axes);

  const colour = {
    measured: new THREE.Color(colours.measured), filled: new THREE.Color(colours.filled),
    selected: new THREE.Color(colours.selected), bone: new THREE.Color(colours.bone || '#c9d1db'),
    warning: new THREE.Color(colours.warning || '#ff3b6b'),
  };

  let mesh = null, trail = null, trailGeom = null, bones = null, bonesGeom = null;
  let trial = null;        // {points, states, frames, markers, scale, body}
  let frame = 0, selected = -1, showTrail = false, showBones = true, upAxis = 'z', follow = true;
  let followed = null;     // the world position the camera follows (smoothed body centre), null: not yet
  let pending = false;
  const stats = { renders: 0, lastRenderMs: 0, bones: 0, warnings: 0, warned: [] };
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

  // World position of the sample at index i (points[i * 3 ...]) of the trial.
  const tmp = new THREE.Vector3();
  function world(points, i, out = tmp) {
    return out.set(points[i * 3], points[i * 3 + 1], points[i * 3 + 2]).multiplyScalar(trial.scale).applyMatrix4(dataGroup.matrixWorld);
  }

  // The world box of the markers shown at frame f (empty when none is).
  function bodyBox(f) {
    const box = new THREE.Box3();
    if (!trial) return box;
    const { points, states, markers } = trial;
    for (let m = 0; m < markers; m++) {
      const i = f * markers + m;
      if (states[i] === 1 || Number.isNaN(points[i * 3])) continue;
      box.expandByPoint(world(points, i));
    }
    return box;
  }

  // The floor grid spans the capture volume (core's 1st–99th percentiles of every coordinate) plus half a metre
  // each side, at its floor, in 0.5 m squares (1 m beyond 12 m).
  function placeGrid() {
    if (grid) { scene.remove(grid); grid.geometry.dispose(); grid.material.dispose(); grid = null; }
    const body = trial && trial.body;
    const box = new THREE.Box3();
    if (body && body.low && body.high) {
      for (const c of [0, 1, 2, 3, 4, 5, 6, 7]) {
        const p = [0, 1, 2].map((a) => ((c >> a) & 1 ? body.high[a] : body.low[a]) * trial.scale);
        box.expandByPoint(new THREE.Vector3(...p).applyMatrix4(dataGroup.matrixWorld));
      }
    }
    if (box.isEmpty() || !Number.isFinite(box.min.x)) box.set(new THREE.Vector3(-2, 0, -2), new THREE.Vector3(2, 2, 2));
    const span = Math.max(box.max.x - box.min.x, box.max.z - box.min.z) + 1;
    const cell = span > 12 ? 1 : 0.5;
    const size = Math.max(2, Math.ceil(span / (2 * cell)) * 2 * cell);
    grid = floorGrid(size, cell, 0x9aa6b4, 0x56616e);
    grid.position.set((box.min.x + box.max.x) / 2, box.min.y, (box.min.z + box.max.z) / 2);
    grid.userData.size = size;
    scene.add(grid);
  }

  // Points the camera at the body in the current frame (a walk can cover many metres: framing the whole trial
  // would make markers specks) from the distance at which the body's bounding sphere just fits the narrower of
  // the two fields of view.
  function frameCamera() {
    if (!trial) return;
    let box = bodyBox(frame);
    for (let f = 0; box.isEmpty() && f < trial.frames; f += Math.max(1, Math.floor(trial.frames / 50))) box = bodyBox(f);
    if (box.isEmpty()) box.set(new THREE.Vector3(-1, 0, -1), new THREE.Vector3(1, 2, 1));
    const centre = box.getCenter(new THREE.Vector3());
    const radius = Math.max(0.25, box.getSize(new THREE.Vector3()).length() / 2);
    const vfov = THREE.MathUtils.degToRad(camera.fov);
    const hfov = 2 * Math.atan(Math.tan(vfov / 2) * camera.aspect);
    const distance = (radius / Math.sin(Math.min(vfov, hfov) / 2)) * 1.05;
    const direction = new THREE.Vector3(1.6, 0.55, 2.6).normalize();
    controls.target.copy(centre);
    followed = centre.clone();
    camera.position.copy(centre).addScaledVector(direction, distance);
    camera.near = distance / 200;
    camera.far = distance * 200;
    camera.updateProjectionMatrix();
    controls.update();
    requestRender();
  }

  function disposeOf(object) {
    if (!object) return;
    dataGroup.remove(object);
    object.geometry.dispose();
    object.material.dispose();
  }

  function setTrial(t) {
    disposeOf(mesh); disposeOf(trail); disposeOf(bones);
    mesh = trail = trailGeom = bones = bonesGeom = null;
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
    const links = t.body && t.body.bones ? t.body.bones.length / 2 : 0;
    bonesGeom = new THREE.BufferGeometry();
    bonesGeom.setAttribute('position', new THREE.BufferAttribute(new Float32Array(Math.max(1, links) * 6), 3));
    bonesGeom.setAttribute('color', new THREE.BufferAttribute(new Float32Array(Math.max(1, links) * 6), 3));
    bones = new THREE.LineSegments(bonesGeom, new THREE.LineBasicMaterial({ vertexColors: true }));
    bones.frustumCulled = false;
    bones.scale.setScalar(scale);
    dataGroup.add(bones);
    applyUpAxis(dataGroup, upAxis);
    placeGrid();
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
    if (follow && nv) followBody(cx / nv, cy / nv, cz / nv);
    mesh.count = markers;
    mesh.instanceMatrix.needsUpdate = true;
    mesh.instanceColor.needsUpdate = true;
    updateBones();
    updateTrail();
    requestRender();
  }

  // The links whose two ends are shown at this frame; a link with a filled end is in the warning colour when its
  // length now is farther from its usual length than its tolerance (both from core, in the trial's units).
  function updateBones() {
    if (!bones) return;
    let n = 0, warnings = 0;
    const warned = [];
    const body = trial.body;
    if (showBones && body && body.bones) {
      const { points, states, markers } = trial;
      const pos = bonesGeom.attributes.position.array, cols = bonesGeom.attributes.color.array;
      const base = frame * markers;
      for (let k = 0; k < body.bones.length / 2; k++) {
        const a = base + body.bones[2 * k], b = base + body.bones[2 * k + 1];
        if (states[a] === 1 || states[b] === 1 || Number.isNaN(points[a * 3]) || Number.isNaN(points[b * 3])) continue;
        const dx = points[a * 3] - points[b * 3], dy = points[a * 3 + 1] - points[b * 3 + 1], dz = points[a * 3 + 2] - points[b * 3 + 2];
        const off = (states[a] === 2 || states[b] === 2) && Math.abs(Math.hypot(dx, dy, dz) - body.lengths[k]) > body.tolerances[k];
        if (off) { warnings++; warned.push(k); }
        const c = off ? colour.warning : colour.bone;
        for (const [j, s] of [[0, a], [1, b]]) {
          const o = (n * 2 + j) * 3;
          pos[o] = points[s * 3]; pos[o + 1] = points[s * 3 + 1]; pos[o + 2] = points[s * 3 + 2];
          cols[o] = c.r; cols[o + 1] = c.g; cols[o + 2] = c.b;
        }
        n++;
      }
      bonesGeom.attributes.position.needsUpdate = true;
      bonesGeom.attributes.color.needsUpdate = true;
    }
    bonesGeom.setDrawRange(0, n * 2);
    stats.bones = n;
    stats.warnings = warnings;
    stats.warned = warned;
  }

  // Moves camera and target towards the body's centre (the orbit the user chose is kept): FOLLOW_RATE of the
  // way per frame shown, so markers appearing and vanishing in gaps do not shake the view, at once after a jump
  // (scrubbing). Only horizontally: the body bobbing up and down as it walks would shake the view too.
  const followTmp = new THREE.Vector3();
  function followBody(x, y, z) {
    followTmp.set(x, y, z).multiplyScalar(trial.scale).applyMatrix4(dataGroup.matrixWorld);
    followTmp.y = controls.target.y;
    if (!followed) { followed = followTmp.clone(); return; }
    const jump = followed.distanceTo(followTmp) > FOLLOW_SNAP_M;
    const next = jump ? followTmp.clone() : followed.clone().lerp(followTmp, FOLLOW_RATE);
    const dx = next.x - followed.x, dz = next.z - followed.z;
    camera.position.x += dx; camera.position.z += dz;
    controls.target.x += dx; controls.target.z += dz;
    controls.update();
    followed = next;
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

  // How the body at the current frame sits in the view: the bounding box of its markers projected to the screen,
  // as shares of the view's width and height, and whether every marker shown is inside the view.
  function framing() {
    if (!trial) return null;
    const { points, states, markers } = trial;
    camera.updateMatrixWorld();
    let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity, n = 0, inside = 0;
    const v = new THREE.Vector3();
    for (let m = 0; m < markers; m++) {
      const i = frame * markers + m;
      if (states[i] === 1 || Number.isNaN(points[i * 3])) continue;
      world(points, i, v).project(camera);
      n++;
      if (Math.abs(v.x) <= 1 && Math.abs(v.y) <= 1 && v.z < 1) inside++;
      x0 = Math.min(x0, v.x); x1 = Math.max(x1, v.x); y0 = Math.min(y0, v.y); y1 = Math.max(y1, v.y);
    }
    if (!n) return { markers: 0, inside: 0, width: 0, height: 0, share: 0 };
    const width = (x1 - x0) / 2, height = (y1 - y0) / 2;
    return { markers: n, inside, width, height, share: Math.max(width, height) };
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
    setBones(on) { showBones = on; update(); },
    setFollow(on) { follow = on; followed = null; update(); },
    setUpAxis(a) { upAxis = a; applyUpAxis(dataGroup, upAxis); if (trial) { placeGrid(); update(); } frameCamera(); },
    get upAxis() { return upAxis; },
    resetView: frameCamera,
    framing,
    get grid() { return grid ? { size: grid.userData.size, centre: grid.position.toArray() } : null; },
    get camera() { return { position: camera.position.toArray(), target: controls.target.toArray(), up: camera.up.toArray() }; },
    renderNow: render,
    info() {
      const gl = renderer.getContext();
      const dbg = gl.getExtension('WEBGL_debug_renderer_info');
      return { renderer: dbg ? gl.getParameter(dbg.UNMASKED_RENDERER_WEBGL) : 'unknown', visible: mesh ? countVisible() : 0, bones: stats.bones, warnings: stats.warnings };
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
