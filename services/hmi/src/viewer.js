// The 3D view: three.js scene in the robot base frame (mm, z up), orbit/pan/zoom, the CAD part,
// the control-point markers with their tool frames (paper Fig. 2: x red, y green, z blue) and
// the job's result (scan, registered CAD, residual heatmap, moved points as in Fig. 5).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { OBJLoader } from 'three/addons/loaders/OBJLoader.js';
import { PLYLoader } from 'three/addons/loaders/PLYLoader.js';
import { STLLoader } from 'three/addons/loaders/STLLoader.js';
import { mergeGeometries } from 'three/addons/utils/BufferGeometryUtils.js';

const COLOURS = { p1: 0x1f6feb, p2: 0x2da44e, path: 0xff8c00, u: 0x8c959f, cad: 0xd000d0, moved: 0x00b8d4 };
const UNIT_SCALE = { mm: 1, m: 1000, in: 25.4 };

// The cad service's pose {position, quaternion [w,x,y,z]} and units as one matrix (base ← file).
export function placementMatrix(units, pose) {
  const s = UNIT_SCALE[units] ?? 1;
  const m = new THREE.Matrix4().makeScale(s, s, s);
  if (!pose) return m;
  const [w, x, y, z] = pose.quaternion;
  const placed = new THREE.Matrix4().compose(new THREE.Vector3(...pose.position), new THREE.Quaternion(x, y, z, w),
    new THREE.Vector3(1, 1, 1));
  return placed.multiply(m);
}

// Mesh or cloud bytes → one BufferGeometry in file units, in the browser (the cad service only
// reports ids and boxes). null for formats three.js cannot read here (OFF, 3MF, glTF with
// external buffers): such a part can still be picked and used in a job, just not drawn.
export async function parseGeometry(buffer, format) {
  switch (format) {
    case 'stl': return new STLLoader().parse(buffer);
    case 'ply': {
      const loader = new PLYLoader();
      loader.setCustomPropertyNameMapping({ residual: ['residual_mm'] });
      return loader.parse(buffer);
    }
    case 'obj': return merged(new OBJLoader().parse(new TextDecoder().decode(buffer)));
    case 'glb': case 'gltf': return merged((await new GLTFLoader().parseAsync(buffer, '')).scene);
    default: return null;
  }
}

function merged(root) {
  root.updateMatrixWorld(true);
  const parts = [];
  root.traverse((o) => {
    if (!o.isMesh) return;
    const g = o.geometry.index ? o.geometry.toNonIndexed() : o.geometry.clone();
    for (const name of Object.keys(g.attributes)) if (name !== 'position') g.deleteAttribute(name);
    parts.push(g.applyMatrix4(o.matrixWorld));
  });
  return parts.length ? mergeGeometries(parts) : null;
}

// A 4×4 row-major transform as JSON rows → Matrix4.
export function matrixFromRows(rows) { return new THREE.Matrix4().set(...rows.flat()); }

// Blue → green → yellow → red over [0, max].
export function heatColour(t, out = new THREE.Color()) {
  const x = Math.min(Math.max(t, 0), 1);
  const stops = [[0.13, 0.25, 1], [0.13, 1, 0.25], [1, 0.88, 0.13], [1, 0.13, 0.13]];
  const f = x * 3, i = Math.min(Math.floor(f), 2), r = f - i;
  const a = stops[i], b = stops[i + 1];
  return out.setRGB(a[0] + (b[0] - a[0]) * r, a[1] + (b[1] - a[1]) * r, a[2] + (b[2] - a[2]) * r);
}

export class Viewer {
  constructor(container) {
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio);
    container.prepend(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xdfe4ea);
    this.camera = new THREE.PerspectiveCamera(40, 1, 1, 1e5);
    this.camera.up.set(0, 0, 1);  // the robot base frame is z up
    this.camera.position.set(500, -500, 400);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener('change', () => this.render());
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 2.2));
    this.light = new THREE.DirectionalLight(0xffffff, 1.6);
    this.scene.add(this.light, this.light.target);
    this.cadGroup = new THREE.Group();
    this.markerGroup = new THREE.Group();
    this.resultGroup = new THREE.Group();
    this.scene.add(this.cadGroup, this.markerGroup, this.resultGroup);
    this.size = 100;
    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
  }

  resize() {
    const { clientWidth: w, clientHeight: h } = this.container;
    if (!w || !h) return;
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.render();
  }

  render() {
    this.light.position.copy(this.camera.position);
    this.light.target.position.copy(this.controls.target);
    this.renderer.render(this.scene, this.camera);
  }

  static clear(group) {
    for (const child of [...group.children]) {
      group.remove(child);
      child.traverse((o) => { o.geometry?.dispose(); o.material?.dispose?.(); });
    }
  }

  // geometry in file units; matrix from placementMatrix. Fits the camera to the part.
  showCad(geometry, matrix) {
    Viewer.clear(this.cadGroup);
    Viewer.clear(this.markerGroup);
    Viewer.clear(this.resultGroup);
    geometry.computeVertexNormals();
    const mesh = new THREE.Mesh(geometry, new THREE.MeshStandardMaterial({
      color: 0xb8bec6, metalness: 0.3, roughness: 0.6, flatShading: true, side: THREE.DoubleSide,
      polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1 }));
    mesh.matrixAutoUpdate = false;
    mesh.matrix.copy(matrix);
    this.cadGroup.add(mesh);
    this.cadMesh = mesh;
    mesh.updateMatrixWorld(true);
    const box = new THREE.Box3().setFromObject(mesh);
    this.fit(box);
    return box;
  }

  fit(box, direction = new THREE.Vector3(0.45, 1.0, 0.8)) {
    this.box = box;
    const centre = box.getCenter(new THREE.Vector3());
    const radius = Math.max(box.getSize(new THREE.Vector3()).length() / 2, 1);
    this.size = radius;
    const distance = radius / Math.sin(THREE.MathUtils.degToRad(this.camera.fov / 2)) * 1.1;
    this.camera.near = distance / 100;
    this.camera.far = distance * 100;
    this.camera.position.copy(centre).addScaledVector(direction.clone().normalize(), distance);
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(centre);
    this.controls.update();
    this.render();
  }

  view(name) {
    if (!this.box) return;
    const dirs = { iso: [0.45, 1.0, 0.8], top: [0, -0.001, 1], front: [0, -1, 0.15] };
    this.fit(this.box, new THREE.Vector3(...(dirs[name] ?? dirs.iso)));
  }

  // The view of a stripe scanner (DESIGN.md §4): its camera centre (Dp, 0, Ds) in the scanner
  // frame S, looking along −x of S to the middle of its depth range; S in the base frame is
  // robot_pose · hand_eye. Picks made from here approach the seam as the scanner sees it.
  lookFromScanner({ calibration: c, robot_pose, hand_eye }) {
    const pose = (p) => placementMatrix('mm', p);
    const T = pose(robot_pose).multiply(pose(hand_eye));
    const d = (c.depth_range_mm[0] + c.depth_range_mm[1]) / 2;
    const eye = new THREE.Vector3(c.Dp, 0, c.Ds).applyMatrix4(T);
    const target = new THREE.Vector3(c.Dp - d, 0, c.Ds).applyMatrix4(T);
    this.camera.position.copy(eye);
    this.camera.near = d / 100;
    this.camera.far = d * 100;
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(target);
    this.controls.update();
    this.render();
  }

  // The pick ray of a click at client coordinates: from the camera through the pixel (DESIGN.md §3).
  rayAt(clientX, clientY) {
    const r = this.renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(((clientX - r.left) / r.width) * 2 - 1, -((clientY - r.top) / r.height) * 2 + 1);
    const caster = new THREE.Raycaster();
    caster.setFromCamera(ndc, this.camera);
    return { origin: caster.ray.origin.toArray(), direction: caster.ray.direction.toArray() };
  }

  // Client coordinates of a base-frame point (for tests and labels).
  toScreen(p) {
    const v = new THREE.Vector3(...p).project(this.camera);
    const r = this.renderer.domElement.getBoundingClientRect();
    return { x: r.left + (v.x + 1) / 2 * r.width, y: r.top + (1 - v.y) / 2 * r.height };
  }

  marker(kind, position, colour, radius) {
    // Markers draw over the part (no depth test): a weld point sits in a corner, half hidden.
    const m = new THREE.Mesh(new THREE.SphereGeometry(radius, 16, 12), new THREE.MeshBasicMaterial({ color: colour, depthTest: false }));
    m.renderOrder = 2;
    m.position.set(...position);
    m.userData.kind = kind;
    return m;
  }

  static line(points, colour, extra = {}) {
    const g = new THREE.BufferGeometry().setFromPoints(points.map((p) => new THREE.Vector3(...p)));
    const line = new THREE.Line(g, new THREE.LineBasicMaterial({ color: colour, depthTest: false, ...extra }));
    line.renderOrder = 1;
    return line;
  }

  // Control points of the cad service's path response: p1 blue, p2 green, u grey, the weld
  // frame's axes (columns of weld.matrix), and the path polyline through the weld points.
  setControlPoints(points) {
    Viewer.clear(this.markerGroup);
    const r = this.size * 0.015, axis = this.size * 0.15;
    points.forEach((cp, i) => {
      this.markerGroup.add(this.marker('p1', cp.p1, COLOURS.p1, r), this.marker('p2', cp.p2, COLOURS.p2, r));
      this.markerGroup.add(Viewer.line([cp.p1, cp.p2], COLOURS.u));
      const frame = new THREE.Group();
      frame.userData = { kind: 'frame', index: i };
      const m = cp.weld.matrix, o = cp.weld.position;
      [[0xe02020, 0], [0x20b020, 1], [0x2050e0, 2]].forEach(([colour, c]) => {
        const dir = [m[0][c], m[1][c], m[2][c]];
        const arrow = new THREE.ArrowHelper(new THREE.Vector3(...dir), new THREE.Vector3(...o), axis, colour, axis * 0.25, axis * 0.12);
        arrow.userData = { kind: 'axis', axis: 'xyz'[c], direction: dir };
        arrow.traverse((o) => { if (o.material) o.material.depthTest = false; o.renderOrder = 3; });
        frame.add(arrow);
      });
      this.markerGroup.add(frame);
    });
    if (points.length > 1) this.markerGroup.add(Viewer.line(points.map((cp) => cp.p2), COLOURS.path, { linewidth: 2 }));
    this.render();
  }

  // What is drawn, read back from the scene (window.seampathState exposes it to tests).
  drawnMarkers() {
    const out = [];
    this.markerGroup.children.forEach((o) => {
      if (o.userData.kind === 'p1' || o.userData.kind === 'p2') out.push({ kind: o.userData.kind, position: o.position.toArray() });
      if (o.userData.kind === 'frame') {
        const axes = {};
        o.children.forEach((a) => { axes[a.userData.axis] = a.userData.direction; });
        out.push({ kind: 'frame', index: o.userData.index, position: o.children[0].position.toArray(), axes });
      }
    });
    return out;
  }

  // The job's result: scan (mesh or points), the CAD moved by T, CAD points (magenta) and
  // translated points (cyan) with the correction between them, optional residual colours.
  showResult({ scan, transform, controlPoints, residuals, showNominal }) {
    Viewer.clear(this.resultGroup);
    if (scan) {
      const isMesh = scan.index !== null && scan.index.count > 0;
      const obj = isMesh
        ? new THREE.Mesh(scan, new THREE.MeshStandardMaterial({ color: 0x3b8ea5, side: THREE.DoubleSide, transparent: true, opacity: 0.75 }))
        : new THREE.Points(scan, new THREE.PointsMaterial({ color: 0x3b8ea5, size: this.size * 0.004 }));
      if (isMesh) scan.computeVertexNormals();
      obj.userData.kind = 'scan';
      this.resultGroup.add(obj);
    }
    if (transform && this.cadMesh) {
      const reg = new THREE.Mesh(this.cadMesh.geometry.clone(), new THREE.MeshStandardMaterial({
        color: 0xd0a060, transparent: true, opacity: residuals ? 0.2 : 0.35, depthWrite: false, flatShading: true,
        side: THREE.DoubleSide }));  // no depth write: the scan shows through, no z-fighting stripes
      reg.matrixAutoUpdate = false;
      reg.matrix.copy(matrixFromRows(transform)).multiply(this.cadMesh.matrix);
      reg.userData.kind = 'registered-cad';
      this.resultGroup.add(reg);
    }
    if (residuals) {
      const { geometry, max } = residuals;
      const values = geometry.getAttribute('residual');
      const colours = new Float32Array(values.count * 3);
      const c = new THREE.Color();
      for (let i = 0; i < values.count; i++) {
        const d = values.getX(i);
        if (Number.isFinite(d)) heatColour(d / max, c); else c.setRGB(0.6, 0.6, 0.6);
        c.toArray(colours, i * 3);
      }
      geometry.setAttribute('color', new THREE.BufferAttribute(colours, 3));
      const pts = new THREE.Points(geometry, new THREE.PointsMaterial({ vertexColors: true, size: this.size * 0.006 }));
      pts.userData.kind = 'residuals';
      this.resultGroup.add(pts);
    }
    const r = this.size * 0.02;
    for (const cp of controlPoints ?? []) {
      this.resultGroup.add(this.marker('cad-point', cp.cad, COLOURS.cad, r));
      this.resultGroup.add(this.marker('translated-point', cp.translated, COLOURS.moved, r));
      this.resultGroup.add(Viewer.line([cp.cad, cp.translated], COLOURS.moved));
    }
    this.setNominalVisible(showNominal);
  }

  setNominalVisible(visible) {
    this.cadGroup.visible = visible;
    this.markerGroup.visible = visible;
    this.render();
  }

  clearResult() {
    Viewer.clear(this.resultGroup);
    this.setNominalVisible(true);
  }
}
