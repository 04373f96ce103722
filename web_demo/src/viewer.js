// The 3D view (three.js): the scene (ground, obstacles, location labels), the planned path, and the
// character as a THREE.Bone hierarchy from Module.skeleton() with a capsule per bone, played from
// the per-frame local rotations and translations; the camera follows the Hips.
//
// Coordinates: Y up, meters, the scene's [x, z] on the ground plane (as the module's motion).
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

function textSprite(text, { color = '#1d2b3a', background = 'rgba(255,255,255,0.85)', height = 0.7 } = {}) {
  const canvas = document.createElement('canvas');
  const ctx = canvas.getContext('2d');
  const font = '600 44px system-ui, sans-serif';
  ctx.font = font;
  const w = Math.ceil(ctx.measureText(text).width) + 28;
  canvas.width = w;
  canvas.height = 64;
  ctx.font = font;
  ctx.fillStyle = background;
  ctx.fillRect(0, 0, w, 64);
  ctx.fillStyle = color;
  ctx.textBaseline = 'middle';
  ctx.fillText(text, 14, 34);
  const tex = new THREE.CanvasTexture(canvas);
  tex.colorSpace = THREE.SRGBColorSpace;
  const sprite = new THREE.Sprite(new THREE.SpriteMaterial({ map: tex, depthTest: false, transparent: true }));
  sprite.scale.set((height * w) / 64, height, 1);
  sprite.renderOrder = 10;
  return sprite;
}

function disposeTree(obj) {
  obj.traverse((o) => {
    o.geometry?.dispose();
    if (o.material) {
      o.material.map?.dispose();
      o.material.dispose();
    }
  });
}

export class Viewer {
  constructor(container) {
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
    this.renderer.shadowMap.enabled = false;
    container.appendChild(this.renderer.domElement);

    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xdfe8ef);
    this.scene.fog = new THREE.Fog(0xdfe8ef, 40, 110);
    this.camera = new THREE.PerspectiveCamera(45, 1, 0.05, 400);
    this.camera.position.set(6, 6, -9);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.set(0, 1, 0);
    this.controls.maxPolarAngle = Math.PI * 0.49;
    this.controls.update();

    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x667755, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.8);
    sun.position.set(10, 20, 5);
    this.scene.add(sun);

    this.sceneGroup = new THREE.Group();
    this.scene.add(this.sceneGroup);
    this.pathGroup = new THREE.Group();
    this.scene.add(this.pathGroup);
    this.characterRoot = new THREE.Group();
    this.scene.add(this.characterRoot);

    this.sceneText = null;
    this.motion = null;
    this.frame = 0;
    this.playing = true;
    this.follow = true;   // the camera follows the Hips
    this.time = 0;
    this.listeners = [];
    this.hipsWorld = new THREE.Vector3();
    this.lastHips = null;
    this.clock = new THREE.Clock();

    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
    this.renderer.setAnimationLoop(() => this.tick());
  }

  resize() {
    const w = Math.max(1, this.container.clientWidth);
    const h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  onFrame(fn) {
    this.listeners.push(fn);
  }

  /** Builds the scene from its JSON text (ground, obstacles, location labels). */
  setScene(sceneText) {
    if (sceneText === this.sceneText) return;
    this.sceneText = sceneText;
    disposeTree(this.sceneGroup);
    this.sceneGroup.clear();
    const sc = JSON.parse(sceneText);
    const min = sc.bounds?.min ?? [-25, -25];
    const max = sc.bounds?.max ?? [25, 25];
    const sx = max[0] - min[0] + 20, sz = max[1] - min[1] + 20;
    const ground = new THREE.Mesh(
      new THREE.PlaneGeometry(sx, sz),
      new THREE.MeshLambertMaterial({ color: 0xb9cfa0 }),
    );
    ground.rotation.x = -Math.PI / 2;
    ground.position.set((min[0] + max[0]) / 2, 0, (min[1] + max[1]) / 2);
    this.sceneGroup.add(ground);
    const grid = new THREE.GridHelper(Math.max(sx, sz), Math.max(sx, sz), 0x8fa57a, 0xa6bd8f);
    grid.position.set(ground.position.x, 0.005, ground.position.z);
    this.sceneGroup.add(grid);

    const colours = { building: 0xc9b79c, tree: 0x4f8a3c, fountain: 0x8db3d6, lake: 0x5c8fc4 };
    for (const ob of sc.obstacles ?? []) {
      const name = String(ob.name ?? '');
      const key = Object.keys(colours).find((k) => name.includes(k));
      const material = new THREE.MeshLambertMaterial({ color: key ? colours[key] : 0xa08f7d });
      let mesh;
      if (ob.shape === 'circle') {
        const h = name.includes('tree') ? 3 : name.includes('fountain') ? 0.6 : 1;
        mesh = new THREE.Mesh(new THREE.CylinderGeometry(ob.radius, ob.radius, h, 24), material);
        mesh.position.set(ob.center[0], h / 2, ob.center[1]);
      } else {
        const h = name.includes('building') ? 4 : name.includes('lake') ? 0.05 : 1;
        mesh = new THREE.Mesh(new THREE.BoxGeometry(ob.size[0], h, ob.size[1]), material);
        mesh.position.set(ob.center[0], h / 2, ob.center[1]);
        // The scene's yaw turns +x towards +z (include/s2m/path/world.hpp); three's rotation.y the other way.
        mesh.rotation.y = -((ob.yaw_deg ?? 0) * Math.PI) / 180;
      }
      this.sceneGroup.add(mesh);
    }
    for (const loc of sc.locations ?? []) {
      const marker = new THREE.Mesh(
        new THREE.CylinderGeometry(0.35, 0.35, 0.04, 24),
        new THREE.MeshBasicMaterial({ color: 0xe0862b }),
      );
      marker.position.set(loc.position[0], 0.02, loc.position[1]);
      this.sceneGroup.add(marker);
      const label = textSprite(loc.name);
      label.position.set(loc.position[0], 2.6, loc.position[1]);
      this.sceneGroup.add(label);
    }
    if (sc.start?.position) {
      const label = textSprite('start', { color: '#555', height: 0.45 });
      label.position.set(sc.start.position[0], 0.5, sc.start.position[1]);
      this.sceneGroup.add(label);
    }
  }

  /** The skeleton: a Bone per joint (offsets as positions) and a capsule per bone. */
  buildSkeleton(sk) {
    const key = JSON.stringify([sk.names, sk.parents]);
    if (this.skeletonKey === key) return;
    this.skeletonKey = key;
    disposeTree(this.characterRoot);
    this.characterRoot.clear();
    const n = sk.names.length;
    this.bones = [];
    for (let j = 0; j < n; j++) {
      const b = new THREE.Bone();
      b.name = sk.names[j];
      b.position.set(sk.offsets[3 * j], sk.offsets[3 * j + 1], sk.offsets[3 * j + 2]);
      this.bones.push(b);
    }
    for (let j = 0; j < n; j++) {
      const p = sk.parents[j];
      (p >= 0 ? this.bones[p] : this.characterRoot).add(this.bones[j]);
    }
    this.hipsIndex = Math.max(0, sk.names.findIndex((s) => /^hips$/i.test(s)));
    if (sk.names[this.hipsIndex] === undefined || !/hips/i.test(sk.names[this.hipsIndex]))
      this.hipsIndex = sk.parents.findIndex((p) => p < 0);
    const body = new THREE.MeshStandardMaterial({ color: 0x3b6fb6, roughness: 0.6 });
    const joint = new THREE.MeshStandardMaterial({ color: 0xf2f2f2, roughness: 0.5 });
    const up = new THREE.Vector3(0, 1, 0);
    for (let j = 0; j < n; j++) {
      const p = sk.parents[j];
      const ball = new THREE.Mesh(new THREE.SphereGeometry(0.03, 12, 8), joint);
      this.bones[j].add(ball);
      // No capsule from a root to its child: that link (e.g. joint_Root on the ground to the Hips)
      // is the root motion, not a body part.
      if (p < 0 || sk.parents[p] < 0) continue;
      const off = new THREE.Vector3(sk.offsets[3 * j], sk.offsets[3 * j + 1], sk.offsets[3 * j + 2]);
      const len = off.length();
      if (len < 1e-4) continue;
      const name = sk.names[j].toLowerCase();
      const r = name.includes('head') ? 0.07 : name.includes('spine') || name.includes('chest') ? 0.06 : 0.035;
      const cap = new THREE.Mesh(new THREE.CapsuleGeometry(r, Math.max(0.001, len - 2 * r), 4, 10), body);
      cap.position.copy(off).multiplyScalar(0.5);
      cap.quaternion.setFromUnitVectors(up, off.clone().normalize());
      this.bones[p].add(cap);
    }
    const shadow = new THREE.Mesh(
      new THREE.CircleGeometry(0.35, 24),
      new THREE.MeshBasicMaterial({ color: 0x000000, transparent: true, opacity: 0.18, depthWrite: false }),
    );
    shadow.rotation.x = -Math.PI / 2;
    shadow.position.y = 0.01;
    this.shadow = shadow;
    this.scene.add(shadow);
    this.skeleton = new THREE.Skeleton(this.bones);
  }

  /** Shows a generation result: {result, scene, skeleton, rotations, translations}. */
  show(motion) {
    this.setScene(motion.scene);
    this.buildSkeleton(motion.skeleton);
    this.motion = motion;
    this.joints = motion.skeleton.names.length;
    this.frameCount = motion.result.frameCount;
    this.fps = motion.result.fps;
    this.lastHips = null;

    disposeTree(this.pathGroup);
    this.pathGroup.clear();
    const traj = motion.result.report.planned_trajectory ?? [];
    if (traj.length > 1) {
      const pts = traj.map(([x, z]) => new THREE.Vector3(x, 0.03, z));
      const line = new THREE.Line(
        new THREE.BufferGeometry().setFromPoints(pts),
        new THREE.LineBasicMaterial({ color: 0xd6336c }),
      );
      this.pathGroup.add(line);
    }
    for (const a of motion.result.report.actions ?? []) {
      if (!a.target) continue;
      const ring = new THREE.Mesh(
        new THREE.RingGeometry(0.45, 0.6, 32),
        new THREE.MeshBasicMaterial({ color: 0xd6336c, side: THREE.DoubleSide }),
      );
      ring.rotation.x = -Math.PI / 2;
      ring.position.set(a.target[0], 0.04, a.target[1]);
      this.pathGroup.add(ring);
    }
    this.time = 0;
    this.setFrame(0, true);
    this.playing = true;
  }

  /** Applies frame f's pose to the bones. */
  applyPose(f) {
    const J = this.joints, R = this.motion.rotations, T = this.motion.translations;
    for (let j = 0; j < J; j++) {
      const i = f * J + j;
      const b = this.bones[j];
      b.quaternion.set(R[4 * i], R[4 * i + 1], R[4 * i + 2], R[4 * i + 3]);
      b.position.set(T[3 * i], T[3 * i + 1], T[3 * i + 2]);
    }
  }

  setFrame(f, snapCamera = false) {
    if (!this.motion) return;
    f = Math.max(0, Math.min(this.frameCount - 1, Math.round(f)));
    this.frame = f;
    this.applyPose(f);
    this.characterRoot.updateMatrixWorld(true);
    this.bones[this.hipsIndex].getWorldPosition(this.hipsWorld);
    this.shadow.position.set(this.hipsWorld.x, 0.01, this.hipsWorld.z);
    // The camera follows the Hips: it moves by the Hips' motion, the orbit stays the user's.
    const target = new THREE.Vector3(this.hipsWorld.x, Math.max(0.8, this.hipsWorld.y), this.hipsWorld.z);
    if (snapCamera || !this.lastHips) {
      const offset = this.camera.position.clone().sub(this.controls.target);
      if (snapCamera) offset.set(3, 2.2, -4.6);
      this.controls.target.copy(target);
      this.camera.position.copy(target).add(offset);
    } else if (this.follow) {
      const d = target.clone().sub(this.controls.target);
      this.controls.target.add(d);
      this.camera.position.add(d);
    }
    this.lastHips = target;
    this.controls.update();
    for (const fn of this.listeners) fn(f);
  }

  /** [[x, z], ...]: the rendered Hips bone's world position with each frame's pose applied. */
  hipPositions() {
    if (!this.motion) return [];
    const out = new Array(this.frameCount);
    const hips = this.bones[this.hipsIndex];
    const v = new THREE.Vector3();
    for (let f = 0; f < this.frameCount; f++) {
      this.applyPose(f);
      this.characterRoot.updateMatrixWorld(true);
      hips.getWorldPosition(v);
      out[f] = [v.x, v.z];
    }
    this.applyPose(this.frame);
    this.characterRoot.updateMatrixWorld(true);
    return out;
  }

  tick() {
    const dt = Math.min(0.1, this.clock.getDelta());
    if (this.motion && this.playing) {
      this.time += dt;
      let f = Math.floor(this.time * this.fps);
      if (f >= this.frameCount) {
        this.time = 0;
        f = 0;
      }
      if (f !== this.frame) this.setFrame(f);
    }
    this.renderer.render(this.scene, this.camera);
  }

  play(on = !this.playing) {
    this.playing = on;
    if (on && this.motion) this.time = this.frame / this.fps;
  }

  seek(f) {
    this.setFrame(f);
    this.time = this.frame / this.fps;
  }
}
