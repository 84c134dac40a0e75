// The predictive display's 3D view (seed §3.1): the operator's virtual world in real time, the
// remote robot's reported state as a translucent ghost, contacts, normals, the rendered force,
// the task frame, sensed poses applied. World frame W is z-up, metres (docs/ui_protocol.md).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { TransformControls } from 'three/addons/controls/TransformControls.js';

const COLORS = [0x8a9bb0, 0xb08a62, 0x7fa37a, 0xa07aa8, 0x6f9fb0, 0xb0a060];
const SENSED_MOVE_S = 1.5;  // how long an object takes on screen to go from its modelled to its sensed pose

export function toMatrix(X) {
  const m = new THREE.Matrix4();
  m.compose(new THREE.Vector3(...X.p), new THREE.Quaternion(X.q[1], X.q[2], X.q[3], X.q[0]), new THREE.Vector3(1, 1, 1));
  return m;
}

function setPose(obj, X) {
  obj.position.set(X.p[0], X.p[1], X.p[2]);
  obj.quaternion.set(X.q[1], X.q[2], X.q[3], X.q[0]);
}

// A polyhedron {vertices, faces (CCW loops)} as a triangle mesh (fans: the faces are convex).
function polyGeometry(poly) {
  const pos = [];
  for (const loop of poly.faces) {
    for (let i = 1; i + 1 < loop.length; ++i) {
      for (const k of [loop[0], loop[i], loop[i + 1]]) pos.push(...poly.vertices[k]);
    }
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(pos, 3));
  g.computeVertexNormals();
  return g;
}

function solid(poly, color, opacity = 1) {
  const g = polyGeometry(poly);
  const m = new THREE.Mesh(g, new THREE.MeshStandardMaterial({
    color, roughness: 0.8, metalness: 0.05, flatShading: true,
    transparent: opacity < 1, opacity, depthWrite: opacity >= 1 }));
  const e = new THREE.LineSegments(new THREE.EdgesGeometry(g, 20), new THREE.LineBasicMaterial({
    color: 0x101215, transparent: opacity < 1, opacity: Math.min(1, opacity * 2) }));
  m.add(e);
  return m;
}

function arm(robot, color, opacity, name) {
  const links = [];
  const group = new THREE.Group();
  group.name = name;
  for (const l of robot.links) {
    const g = new THREE.Group();
    g.name = `${name}.link${l.link}`;
    for (const p of l.parts) g.add(solid(p, color, opacity));
    group.add(g);
    links.push(g);
  }
  const grip = robot.gripper;
  for (const p of [grip.palm, grip.finger_left, grip.finger_right]) {
    const s = solid(p, opacity < 1 ? color : 0x59626e, opacity);
    s.name = `${name}.${p.name || 'gripper'}`;
    links[6].add(s);
  }
  return { group, links };
}

export class Scene3D {
  constructor(canvas) {
    // No MSAA under software GL (headless tests on SwiftShader): it costs more than the frame.
    const params = new URLSearchParams(location.search);
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: params.get('aa') !== '0', preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0x20252d);
    this.camera = new THREE.PerspectiveCamera(45, 1, 0.01, 50);
    this.camera.up.set(0, 0, 1);
    this.camera.position.set(1.45, -1.1, 0.62);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.target.set(0.62, -0.15, 0.16);
    this.controls.update();
    this.viewChanged = true;
    this.controls.addEventListener('change', () => { this.viewChanged = true; });
    this.scene.add(new THREE.HemisphereLight(0xdde6f0, 0x303030, 1.4));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(1, -2, 3);
    this.scene.add(sun);
    const grid = new THREE.GridHelper(2, 20, 0x3a4350, 0x2b313a);
    grid.rotation.x = Math.PI / 2;
    this.scene.add(grid);
    this.scene.add(new THREE.AxesHelper(0.15));
    this.bodies = new Map();     // name -> mesh (scene objects and the tool)
    this.overlays = new THREE.Group();  // contacts, normals, force: rebuilt every frame
    this.scene.add(this.overlays);
    this.taskFrame = new THREE.AxesHelper(0.08);
    this.taskFrame.name = 'task_frame';
    this.scene.add(this.taskFrame);
    this.moves = [];             // sensed moves being animated
    this.staged = new THREE.Group();
    this.scene.add(this.staged);
    this.gizmoProxy = new THREE.Object3D();
    this.scene.add(this.gizmoProxy);
    this.gizmo = new TransformControls(this.camera, canvas);
    this.gizmo.setSize(0.45);
    this.gizmo.attach(this.gizmoProxy);
    this.gizmo.addEventListener('dragging-changed', (e) => {
      this.controls.enabled = !e.value;
      this.dragging = e.value;
      if (!e.value) this.snapGizmo();
    });
    this.scene.add(this.gizmo.getHelper());
    this.dragging = false;
    this.X_WE = null;
  }

  build(hello) {
    this.model = hello;
    hello.scene.objects.forEach((o, i) => {
      const isTool = o.name === hello.tool;
      const mesh = solid(o.shape, isTool ? 0xd0b040 : COLORS[i % COLORS.length], isTool ? 0.35 : 1);
      mesh.name = o.name;
      mesh.userData = { object: o.name, shape: o.shape };
      mesh.matrixAutoUpdate = false;
      mesh.matrix.copy(toMatrix(o.X_WO));
      this.scene.add(mesh);
      this.bodies.set(o.name, mesh);
    });
    this.arm = arm(hello.robot, 0xc9ced6, 1, 'puma');
    this.ghost = arm(hello.robot, 0x46c8ff, 0.28, 'ghost');
    this.ghost.group.visible = false;
    this.scene.add(this.arm.group, this.ghost.group);
  }

  // Pose of body `name` as shown (with a sensed move's animation).
  update(frame, nowMs) {
    this.X_WE = frame.X_WE;
    for (const b of frame.bodies) {
      const mesh = this.bodies.get(b.name);
      if (mesh) mesh.matrix.copy(toMatrix(b.X_WO));
    }
    this.animateMoves(nowMs);
    frame.X_WL.forEach((X, i) => setPose(this.arm.links[i], X));
    if (frame.ghost) {
      this.ghost.group.visible = true;
      frame.ghost.X_WL.forEach((X, i) => setPose(this.ghost.links[i], X));
    }
    setPose(this.taskFrame, frame.task_frame.X_WT);
    this.drawOverlays(frame);
    this.drawStaged(frame.staged);
    if (!this.dragging) this.snapGizmo();
  }

  startMoves(moves, nowMs) {
    for (const m of moves) this.moves.push({ ...m, t0: nowMs });
  }

  animateMoves(nowMs) {
    this.moves = this.moves.filter((m) => nowMs - m.t0 < SENSED_MOVE_S * 1000);
    for (const m of this.moves) {
      const mesh = this.bodies.get(m.object);
      if (!mesh) continue;
      const s = Math.min(1, (nowMs - m.t0) / (SENSED_MOVE_S * 1000));
      const a = toMatrix(m.X_WO_from), b = toMatrix(m.X_WO_to);
      const pa = new THREE.Vector3(), qa = new THREE.Quaternion(), pb = new THREE.Vector3(), qb = new THREE.Quaternion(), k = new THREE.Vector3();
      a.decompose(pa, qa, k);
      b.decompose(pb, qb, k);
      mesh.matrix.compose(pa.lerp(pb, s), qa.slerp(qb, s), new THREE.Vector3(1, 1, 1));
    }
  }

  drawStaged(staged) {
    this.staged.clear();
    for (const s of staged) {
      const body = this.model.scene.objects.find((o) => o.name === s.object);
      if (!body) continue;
      const e = new THREE.LineSegments(new THREE.EdgesGeometry(polyGeometry(body.shape)),
        new THREE.LineDashedMaterial({ color: 0xff9a3c, dashSize: 0.01, gapSize: 0.006 }));
      e.computeLineDistances();
      e.matrixAutoUpdate = false;
      e.matrix.copy(toMatrix(s.X_WO));
      this.staged.add(e);
    }
  }

  // The contact's feature on body `name` (type vertex/edge/face, index) as a highlight in W.
  feature(name, f) {
    const mesh = this.bodies.get(name);
    const body = this.model.scene.objects.find((o) => o.name === name);
    if (!mesh || !body) return null;
    const shape = body.shape;
    const V = (k) => new THREE.Vector3(...shape.vertices[k]).applyMatrix4(mesh.matrix);
    const yellow = 0xffd23c;
    if (f.type === 'face' && shape.faces[f.index]) {
      const loop = shape.faces[f.index];
      const pts = loop.map(V);
      const pos = [];
      for (let i = 1; i + 1 < pts.length; ++i) for (const p of [pts[0], pts[i], pts[i + 1]]) pos.push(p.x, p.y, p.z);
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.Float32BufferAttribute(pos, 3));
      return new THREE.Mesh(g, new THREE.MeshBasicMaterial({ color: yellow, transparent: true, opacity: 0.3, side: THREE.DoubleSide, depthTest: false }));
    }
    if (f.type === 'edge' && shape.edges[f.index]) {
      const [a, b] = shape.edges[f.index];
      const g = new THREE.BufferGeometry().setFromPoints([V(a), V(b)]);
      return new THREE.Line(g, new THREE.LineBasicMaterial({ color: yellow, depthTest: false }));
    }
    if (f.type === 'vertex' && shape.vertices[f.index]) {
      const s = new THREE.Mesh(new THREE.SphereGeometry(0.004), new THREE.MeshBasicMaterial({ color: yellow, depthTest: false }));
      s.position.copy(V(f.index));
      return s;
    }
    return null;
  }

  // An arrow drawn over everything (the normals and the force are inside the gripper).
  static arrow(dir, at, length, color, head, width) {
    const a = new THREE.ArrowHelper(dir, at, length, color, head, width);
    a.traverse((o) => { if (o.material) { o.material.depthTest = false; o.material.transparent = true; } o.renderOrder = 10; });
    return a;
  }

  drawOverlays(frame) {
    for (const c of this.overlays.children) c.geometry?.dispose?.();
    this.overlays.clear();
    for (const c of frame.contacts) {
      for (const [name, f] of [[c.mo, c.f1], [c.env, c.f2]]) {
        const h = this.feature(name, f);
        if (h) { h.renderOrder = 5; this.overlays.add(h); }
      }
      const n = new THREE.Vector3(...c.n_W);
      this.overlays.add(Scene3D.arrow(n, new THREE.Vector3(...c.p_W), 0.06, 0x3ce07a, 0.015, 0.008));
    }
    const f = new THREE.Vector3(...frame.force_W);
    if (frame.force_N > 0.05) {
      const at = frame.contacts.length ? new THREE.Vector3(...frame.contacts[0].p_W) : new THREE.Vector3(...frame.X_WE.p);
      const len = Math.min(0.25, 0.01 * frame.force_N + 0.02);  // 1 cm per newton
      this.overlays.add(Scene3D.arrow(f.clone().normalize(), at, len, 0xff4040, 0.02, 0.012));
    }
  }

  // The gizmo sits on E; dragging it away pulls the tool (input.js reads the offset).
  snapGizmo() {
    if (!this.X_WE) return;
    setPose(this.gizmoProxy, this.X_WE);
    this.gizmoRest = { p: this.gizmoProxy.position.clone(), q: this.gizmoProxy.quaternion.clone() };
  }

  // The gizmo's offset from where the drag began: translation [m] and rotation vector [rad], in W.
  gizmoOffset() {
    if (!this.dragging || !this.gizmoRest) return null;
    const dp = this.gizmoProxy.position.clone().sub(this.gizmoRest.p);
    const dq = this.gizmoProxy.quaternion.clone().multiply(this.gizmoRest.q.clone().invert());
    const angle = 2 * Math.acos(Math.min(1, Math.abs(dq.w)));
    const axis = new THREE.Vector3(dq.x, dq.y, dq.z);
    if (axis.length() > 1e-9) axis.normalize().multiplyScalar(dq.w < 0 ? -angle : angle);
    return { dp, rot: axis };
  }

  // The screen position [px] of W point p (tests, latency probes).
  project(p) {
    const v = new THREE.Vector3(...p).project(this.camera);
    const r = this.renderer.domElement.getBoundingClientRect();
    return { x: (v.x + 1) / 2 * r.width, y: (1 - v.y) / 2 * r.height };
  }

  pick(clientX, clientY) {
    const r = this.renderer.domElement.getBoundingClientRect();
    const ray = new THREE.Raycaster();
    ray.setFromCamera(new THREE.Vector2((clientX - r.left) / r.width * 2 - 1, -((clientY - r.top) / r.height) * 2 + 1), this.camera);
    const meshes = [...this.bodies.values()];
    for (const m of meshes) m.updateMatrixWorld();
    const hit = ray.intersectObjects(meshes, false)[0];
    return hit ? hit.object.userData.object : null;
  }

  // Something besides a new frame asks for a redraw: the camera, the gizmo, a sensed move.
  needsRender() {
    return this.viewChanged || this.dragging || this.moves.length > 0;
  }

  render() {
    this.viewChanged = false;
    const c = this.renderer.domElement;
    const w = c.clientWidth, h = c.clientHeight;
    if (c.width !== Math.floor(w * this.renderer.getPixelRatio()) || c.height !== Math.floor(h * this.renderer.getPixelRatio())) {
      this.renderer.setSize(w, h, false);
      this.camera.aspect = w / Math.max(1, h);
      this.viewChanged = true;
      this.camera.updateProjectionMatrix();
    }
    this.renderer.render(this.scene, this.camera);
  }

  // Names in the scene graph (tests).
  names() {
    const out = [];
    this.scene.traverse((o) => { if (o.name) out.push(o.name); });
    return out;
  }
}
