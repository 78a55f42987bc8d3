// The lesson's 3D view: the trial at one frame and, per step, what the filler used there (lines to the auxiliary
// markers, the shells of principle 1, the donor's arrow and pp_i of principle 2, the spheres and projections of
// principle 3, the solver's path, both passes across the gap). Its own three.js renderer, drawn on demand.
//
// Coordinates come in the trial's units (as the explain reply and the points array); the scene works in metres
// (dataGroup scales by UNIT_TO_M and turns the file's up axis to three.js's +Y, as the main view does). Every
// element is added through add(kind, object): `counts()` says how many of each kind are in the scene, which is
// what the browser tests read (not pixels).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { UNIT_TO_M, applyUpAxis, followContainerSize } from '../viewer.js';

const V = (p) => new THREE.Vector3(p[0], p[1], p[2]);

export function createLessonScene(container) {
  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    return { ok: false, error: e };
  }
  renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
  const labels = document.createElement('div');
  labels.className = 'lesson-labels';
  container.replaceChildren(renderer.domElement, labels);

  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x1d232b);
  const camera = new THREE.PerspectiveCamera(40, 1, 0.001, 100);
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.addEventListener('change', () => requestRender());
  scene.add(new THREE.HemisphereLight(0xffffff, 0x3a4050, 2.4));
  const sun = new THREE.DirectionalLight(0xffffff, 1.2);
  sun.position.set(2, 5, 3);
  scene.add(sun);

  const dataGroup = new THREE.Group();
  scene.add(dataGroup);
  let scale = 0.001;            // metres per trial unit
  let items = [];               // [{kind, object, label?}]
  let labelled = [];            // [{el, at: Vector3 in trial units}]
  let pending = false;

  function requestRender() {
    if (pending) return;
    pending = true;
    requestAnimationFrame(() => { pending = false; render(); });
  }
  function render() {
    renderer.render(scene, camera);
    placeLabels();
  }
  followContainerSize(container, renderer, camera, requestRender);

  const tmp = new THREE.Vector3();
  function placeLabels() {
    const w = container.clientWidth, h = container.clientHeight;
    for (const l of labelled) {
      tmp.copy(l.at).applyMatrix4(dataGroup.matrixWorld).project(camera);
      const hidden = tmp.z > 1 || Math.abs(tmp.x) > 1.05 || Math.abs(tmp.y) > 1.05;
      l.el.hidden = hidden;
      if (!hidden) l.el.style.transform = `translate(${((tmp.x + 1) / 2) * w + 8}px, ${((1 - tmp.y) / 2) * h - 8 + l.dy}px)`;
    }
  }

  function clear() {
    for (const it of items) {
      dataGroup.remove(it.object);
      it.object.traverse((o) => { o.geometry?.dispose(); o.material?.dispose?.(); });
    }
    items = [];
    labelled = [];
    labels.replaceChildren();
  }

  function add(kind, object) {
    dataGroup.add(object);
    items.push({ kind, object });
    return object;
  }

  // A text label next to a point (trial units), in the HTML layer over the canvas.
  function label(text, at, colour, dy = 0) {
    const el = document.createElement('div');
    el.className = 'lesson-label';
    el.textContent = text;
    if (colour) el.style.borderColor = colour;
    labels.append(el);
    labelled.push({ el, at: V(at), dy });
  }

  // Point and rod sizes are given in "size units": 1 is 1/400 of the radius the view is framed to (scaleTo), so
  // they read the same whether the view spans a body (metres) or a solver's path (millimetres).
  let sizeUnit = 1;
  const mm = (x) => x * sizeUnit;

  function point(kind, p, colour, radiusMm = 9, { opacity = 1 } = {}) {
    const mat = new THREE.MeshStandardMaterial({ color: colour, roughness: 0.45, transparent: opacity < 1, opacity });
    const m = new THREE.Mesh(new THREE.SphereGeometry(mm(radiusMm), 18, 12), mat);
    m.position.copy(V(p));
    return add(kind, m);
  }

  // Markers of the frame as one instanced mesh of small grey spheres.
  function markers(kind, positions, colour = 0x8796a8, radiusMm = 7) {
    const mesh = new THREE.InstancedMesh(new THREE.SphereGeometry(mm(radiusMm), 12, 8),
      new THREE.MeshStandardMaterial({ color: colour, roughness: 0.6 }), Math.max(1, positions.length));
    const m4 = new THREE.Matrix4();
    positions.forEach((p, k) => { m4.makeTranslation(p[0], p[1], p[2]); mesh.setMatrixAt(k, m4); });
    mesh.count = positions.length;
    mesh.frustumCulled = false;
    return add(kind, mesh);
  }

  // Thin line segments [[a, b], ...] in one colour (the body's links: many, and context only, so not rods).
  function segments(kind, pairs, colour) {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(pairs.flat(2), 3));
    const lines = new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color: colour }));
    lines.frustumCulled = false;
    return add(kind, lines);
  }

  // A solid rod from a to b of radius radiusMm (WebGL draws lines one pixel wide, so thickness needs geometry).
  function rod(kind, a, b, colour, radiusMm = 2, { opacity = 1 } = {}) {
    const va = V(a), vb = V(b);
    const len = va.distanceTo(vb);
    const g = new THREE.CylinderGeometry(mm(radiusMm), mm(radiusMm), Math.max(len, 1e-9), 10, 1);
    const mesh = new THREE.Mesh(g, new THREE.MeshStandardMaterial({ color: colour, roughness: 0.5, transparent: opacity < 1, opacity }));
    mesh.position.copy(va).add(vb).multiplyScalar(0.5);
    mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), vb.clone().sub(va).normalize());
    return add(kind, mesh);
  }

  // A path through pts as a tube of radiusMm size units (lines would be one pixel wide); translucent when
  // opacity < 1.
  function polyline(kind, pts, colour, { radiusMm = 1.6, opacity = 1 } = {}) {
    const vs = pts.map(V);
    if (vs.length < 2) return null;
    const curve = new THREE.CatmullRomCurve3(vs, false, 'centripetal');
    const g = new THREE.TubeGeometry(curve, Math.min(400, vs.length * 4), mm(radiusMm), 8, false);
    const mesh = new THREE.Mesh(g, new THREE.MeshStandardMaterial({ color: colour, roughness: 0.5, transparent: opacity < 1, opacity, depthWrite: opacity >= 1 }));
    mesh.frustumCulled = false;
    return add(kind, mesh);
  }

  // A translucent sphere of `radius` (trial units) around `centre`; `wire` adds a faint wireframe so its curvature
  // reads on screen. With `towards` and `cap`, only the cap of the sphere facing `towards` is drawn, `cap` (trial
  // units, along the surface) either side of that direction: around an estimate, whole spheres of half a metre
  // would hide everything else.
  function shell(kind, centre, radius, colour, { opacity = 0.12, wire = false, towards = null, cap = Infinity } = {}) {
    const group = new THREE.Group();
    const r = Math.max(radius, 1e-9);
    const theta = Math.min(Math.PI, cap / r);
    const geom = (w, h) => new THREE.SphereGeometry(r, w, h, 0, Math.PI * 2, 0, theta);
    group.add(new THREE.Mesh(geom(48, 32), new THREE.MeshStandardMaterial({ color: colour, transparent: true, opacity, depthWrite: false, side: THREE.DoubleSide })));
    if (wire) group.add(new THREE.LineSegments(new THREE.WireframeGeometry(geom(32, 12)),
      new THREE.LineBasicMaterial({ color: colour, transparent: true, opacity: 0.3 })));
    group.position.copy(V(centre));
    if (towards) {
      const dir = V(towards).sub(V(centre));
      if (dir.lengthSq() > 0) group.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), dir.normalize());
    }
    return add(kind, group);
  }

  // An arrow from `from` along `vector` (trial units): a rod and a cone, so it has a width on screen.
  function arrow(kind, from, vector, colour, radiusMm = 2.2) {
    const a = V(from), v = V(vector);
    const len = v.length();
    const group = new THREE.Group();
    if (len > 0) {
      const head = Math.min(len * 0.35, mm(28));
      const mat = new THREE.MeshStandardMaterial({ color: colour, roughness: 0.45 });
      const shaft = new THREE.Mesh(new THREE.CylinderGeometry(mm(radiusMm), mm(radiusMm), len - head, 10), mat);
      shaft.position.y = (len - head) / 2;
      const cone = new THREE.Mesh(new THREE.ConeGeometry(mm(radiusMm * 3), head, 16), mat);
      cone.position.y = len - head / 2;
      group.add(shaft, cone);
      group.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), v.clone().normalize());
    }
    group.position.copy(a);
    return add(kind, group);
  }

  // Sets units and up axis and points the camera at `centre` from `radius` (trial units) away.
  function frame({ units, upAxis }, centre, radius) {
    scale = UNIT_TO_M[units] ?? 0.001;
    dataGroup.scale.setScalar(scale);
    applyUpAxis(dataGroup, upAxis);
    const c = V(centre).applyMatrix4(dataGroup.matrixWorld);
    const r = Math.max(0.002, radius * scale);
    controls.target.copy(c);
    camera.position.set(c.x + r * 1.9, c.y + r * 0.9, c.z + r * 2.4);
    camera.near = r / 100;
    camera.far = r * 100;
    camera.updateProjectionMatrix();
    controls.update();
    requestRender();
  }

  return {
    ok: true,
    scaleTo(radius) { sizeUnit = radius / 400; },
    renderer,
    clear, point, markers, segments, rod, polyline, shell, arrow, label, frame,
    render: requestRender,
    renderNow: render,
    counts() {
      const c = {};
      for (const it of items) c[it.kind] = (c[it.kind] || 0) + 1;
      return c;
    },
    get labels() { return labelled.map((l) => l.el.textContent); },
  };
}
