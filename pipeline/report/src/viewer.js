// SPDX-License-Identifier: GPL-3.0-or-later
// The interactive 3D view of exofit's report.html. Bundled with three.js into one IIFE at build
// time (esbuild) and embedded in the report, so the report works offline from disk.
// Data comes from <script type="application/json" id="exofit-data"> written by the report stage.
import * as THREE from "three";
import { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";

function decodeFloat32(base64) {
  const bytes = Uint8Array.from(atob(base64), (c) => c.charCodeAt(0));
  return new Float32Array(bytes.buffer);
}
function decodeUint32(base64) {
  const bytes = Uint8Array.from(atob(base64), (c) => c.charCodeAt(0));
  return new Uint32Array(bytes.buffer);
}

function meshFromData(item) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute("position", new THREE.BufferAttribute(decodeFloat32(item.positions), 3));
  if (item.indices) geometry.setIndex(new THREE.BufferAttribute(decodeUint32(item.indices), 1));
  geometry.computeVertexNormals();
  geometry.computeBoundingSphere();
  const color = new THREE.Color(item.color || "#cccccc");
  if (item.kind === "points") {
    return new THREE.Points(
      geometry,
      new THREE.PointsMaterial({ color, size: item.pointSize || 4, sizeAttenuation: true }),
    );
  }
  const material = new THREE.MeshStandardMaterial({
    color,
    roughness: 0.7,
    metalness: 0.05,
    transparent: (item.opacity ?? 1) < 1,
    opacity: item.opacity ?? 1,
    side: THREE.DoubleSide,
    depthWrite: (item.opacity ?? 1) >= 1,
  });
  return new THREE.Mesh(geometry, material);
}

function makeLabel(text, color) {
  const canvas = document.createElement("canvas");
  const ctx = canvas.getContext("2d");
  const font = "bold 40px sans-serif";
  ctx.font = font;
  const width = Math.ceil(ctx.measureText(text).width) + 16;
  canvas.width = width;
  canvas.height = 56;
  ctx.font = font;
  ctx.fillStyle = "rgba(255,255,255,0.85)";
  ctx.fillRect(0, 0, width, 56);
  ctx.fillStyle = color;
  ctx.fillText(text, 8, 42);
  const sprite = new THREE.Sprite(
    new THREE.SpriteMaterial({ map: new THREE.CanvasTexture(canvas), depthTest: false }),
  );
  sprite.scale.set((width / 56) * 22, 22, 1);
  sprite.renderOrder = 10;
  return sprite;
}

export function startViewer(root, data) {
  const canvasHost = root.querySelector(".viewer-canvas");
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  canvasHost.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color("#f4f6f8");
  const camera = new THREE.PerspectiveCamera(35, 1, 1, 20000);
  const controls = new OrbitControls(camera, renderer.domElement);
  scene.add(new THREE.HemisphereLight("#ffffff", "#667788", 1.6));
  const sun = new THREE.DirectionalLight("#ffffff", 1.6);
  sun.position.set(1, 2, 3);
  camera.add(sun);
  scene.add(camera);

  // Everything is drawn in the body frame (z up, mm); the report writes it so.
  const groups = {};
  const pickables = [];
  function group(name) {
    if (!groups[name]) {
      groups[name] = new THREE.Group();
      groups[name].name = name;
      scene.add(groups[name]);
    }
    return groups[name];
  }
  for (const item of data.meshes || []) {
    const object = meshFromData(item);
    object.name = item.name;
    group(item.layer).add(object);
    if (item.pickable) pickables.push(object);
  }
  const markers = {};
  for (const [name, lm] of Object.entries(data.landmarks || {})) {
    const sphere = new THREE.Mesh(
      new THREE.SphereGeometry(lm.radius || 5, 16, 12),
      new THREE.MeshStandardMaterial({ color: lm.color || "#d62728" }),
    );
    sphere.position.fromArray(lm.position);
    const label = makeLabel(name, lm.color || "#d62728");
    label.position.fromArray(lm.position).add(new THREE.Vector3(0, 0, 12));
    const g = group("landmarks");
    g.add(sphere);
    g.add(label);
    markers[name] = { sphere, label };
  }
  for (const axis of data.axes || []) {
    const p = new THREE.Vector3().fromArray(axis.point);
    const d = new THREE.Vector3().fromArray(axis.direction).normalize();
    const half = axis.halfLength || 120;
    const geometry = new THREE.BufferGeometry().setFromPoints([
      p.clone().addScaledVector(d, -half),
      p.clone().addScaledVector(d, half),
    ]);
    const line = new THREE.Line(geometry, new THREE.LineBasicMaterial({ color: axis.color || "#1f77b4" }));
    const g = group("axes");
    g.add(line);
    const label = makeLabel(axis.name, axis.color || "#1f77b4");
    label.position.copy(p).addScaledVector(d, half);
    g.add(label);
  }

  // Frame the scan.
  const box = new THREE.Box3();
  for (const g of Object.values(groups)) box.expandByObject(g);
  const centre = box.getCenter(new THREE.Vector3());
  const size = box.getSize(new THREE.Vector3()).length() || 1000;
  camera.up.set(0, 0, 1);
  camera.position.copy(centre).add(new THREE.Vector3(0, size * 0.95, size * 0.2));
  controls.target.copy(centre);
  controls.update();

  function resize() {
    const w = canvasHost.clientWidth || 800;
    const h = canvasHost.clientHeight || 600;
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
  }
  window.addEventListener("resize", resize);
  resize();

  // Layer toggles.
  const toggles = root.querySelector(".viewer-toggles");
  for (const name of Object.keys(groups)) {
    const label = document.createElement("label");
    const box = document.createElement("input");
    box.type = "checkbox";
    box.checked = !(data.hiddenLayers || []).includes(name);
    box.dataset.layer = name;
    groups[name].visible = box.checked;
    box.addEventListener("change", () => {
      groups[name].visible = box.checked;
    });
    label.append(box, " ", name);
    toggles.appendChild(label);
  }

  // Landmark correction: pick a landmark, click the scan, download the override file.
  const overrides = {};
  const picker = root.querySelector(".override-landmark");
  const status = root.querySelector(".override-status");
  for (const [name, lm] of Object.entries(data.landmarks || {})) {
    if (lm.overridable === false) continue;
    const option = document.createElement("option");
    option.value = option.textContent = name;
    picker.appendChild(option);
  }
  const raycaster = new THREE.Raycaster();
  let downAt = null;
  renderer.domElement.addEventListener("pointerdown", (e) => (downAt = [e.clientX, e.clientY]));
  renderer.domElement.addEventListener("pointerup", (e) => {
    if (!root.querySelector(".override-mode").checked || !downAt) return;
    if (Math.hypot(e.clientX - downAt[0], e.clientY - downAt[1]) > 4) return;  // a drag
    const rect = renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(
      ((e.clientX - rect.left) / rect.width) * 2 - 1,
      -((e.clientY - rect.top) / rect.height) * 2 + 1,
    );
    raycaster.setFromCamera(ndc, camera);
    const hit = raycaster.intersectObjects(pickables, false)[0];
    if (!hit) return;
    placeOverride(picker.value, hit.point.toArray());
  });
  function placeOverride(name, bodyPoint) {
    overrides[name] = bodyPoint;
    const marker = markers[name];
    if (marker) {
      marker.sphere.position.fromArray(bodyPoint);
      marker.label.position.fromArray(bodyPoint).add(new THREE.Vector3(0, 0, 12));
      marker.sphere.material.color.set("#ff7f0e");
    }
    status.textContent = `${Object.keys(overrides).length} landmark(s) moved: ${Object.keys(overrides).join(", ")}`;
  }
  function overrideDocument() {
    // Points go back to the scan's frame and millimetres, which the override file uses.
    const m = new THREE.Matrix4().fromArray(data.scanFromBody, 0).transpose();
    const landmarks = {};
    for (const [name, p] of Object.entries(overrides))
      landmarks[name] = new THREE.Vector3().fromArray(p).applyMatrix4(m).toArray();
    return { ...data.overrideTemplate, landmarks_mm: landmarks };
  }
  root.querySelector(".override-download").addEventListener("click", () => {
    const blob = new Blob([JSON.stringify(overrideDocument(), null, 1)], { type: "application/json" });
    const a = document.createElement("a");
    a.href = URL.createObjectURL(blob);
    a.download = "override.json";
    document.body.appendChild(a);
    a.click();
    a.remove();
  });

  let frames = 0;
  function animate() {
    requestAnimationFrame(animate);
    controls.update();
    renderer.render(scene, camera);
    frames += 1;
  }
  animate();
  // A small handle for tests and for people with a console.
  window.exofitViewer = {
    frames: () => frames,
    setLayer: (name, visible) => {
      const box = toggles.querySelector(`input[data-layer="${name}"]`);
      if (box && box.checked !== visible) box.click();
    },
    layers: () => Object.fromEntries(Object.entries(groups).map(([k, g]) => [k, g.visible])),
    drawnObjects: () => {
      let n = 0;
      scene.traverseVisible((o) => (n += o.isMesh || o.isPoints || o.isLine ? 1 : 0));
      return n;
    },
    placeOverride,
    overrideDocument,
  };
}

window.addEventListener("DOMContentLoaded", () => {
  const root = document.querySelector("#viewer");
  const dataNode = document.querySelector("#exofit-data");
  if (root && dataNode) startViewer(root, JSON.parse(dataNode.textContent));
});
