// The 3D viewer of surfscout's HTML report (docs/reports.md).
//
// Bundled by esbuild into one classic script, because Chromium refuses ES
// modules and fetch() on file:// pages. The report lists its views in
// window.SURFSCOUT_VIEWS; each view's data sit in classic scripts that assign
// window.SURFSCOUT_DATA[key] and are loaded on demand with <script> elements,
// so a sweep's many runs are not all parsed at page load.
//
// Frame: W (z up, metres). When the first view is drawn the page's root
// element gets data-viewer-ready="1", and data-viewer-view holds the index of
// the view drawn last. A failure sets data-viewer-ready="error", is shown in
// the viewer and is reported with console.error, which the browser test
// treats as fatal.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const kClearColor = 0xf3f4f6;
const kMeshColor = 0xb4b4b4;
const kLowConfidenceColor = 0xe0115f;
const kTrajectoryColor = 0xff7f0e;
const kSectorColor = 0x4a6fa5;
const kBoxColor = 0x222222;
// matplotlib's viridis at 0, 0.25, 0.5, 0.75, 1: the plots colour confidence
// the same way.
const kViridis = [
  [0.267, 0.005, 0.329],
  [0.229, 0.322, 0.546],
  [0.128, 0.567, 0.551],
  [0.369, 0.789, 0.383],
  [0.993, 0.906, 0.144],
];

function viridis(t, out, offset) {
  const x = Math.min(1, Math.max(0, Number.isFinite(t) ? t : 0)) * (kViridis.length - 1);
  const i = Math.min(kViridis.length - 2, Math.floor(x));
  const f = x - i;
  for (let c = 0; c < 3; ++c) {
    out[offset + c] = kViridis[i][c] * (1 - f) + kViridis[i + 1][c] * f;
  }
}

function decode(base64, ArrayType) {
  const bytes = Uint8Array.from(atob(base64), (ch) => ch.charCodeAt(0));
  return new ArrayType(bytes.buffer);
}

const loaded = new Map();
function loadScript(src) {
  if (!loaded.has(src)) {
    loaded.set(
      src,
      new Promise((resolve, reject) => {
        const script = document.createElement('script');
        script.src = src;
        script.onload = resolve;
        script.onerror = () => reject(new Error(`cannot load ${src}`));
        document.head.appendChild(script);
      }),
    );
  }
  return loaded.get(src);
}

async function viewData(key, src) {
  await loadScript(src);
  const data = window.SURFSCOUT_DATA && window.SURFSCOUT_DATA[key];
  if (!data) throw new Error(`${src} does not define SURFSCOUT_DATA["${key}"]`);
  return data;
}

function boxEdges(boxes, color, opacity) {
  const geometries = boxes.map(([x0, y0, z0, x1, y1, z1]) => {
    const edges = new THREE.EdgesGeometry(new THREE.BoxGeometry(x1 - x0, y1 - y0, z1 - z0));
    edges.translate((x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2);
    return edges;
  });
  const positions = geometries.flatMap((g) => Array.from(g.getAttribute('position').array));
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(positions, 3));
  const material = new THREE.LineBasicMaterial({ color, transparent: opacity < 1, opacity });
  return new THREE.LineSegments(geometry, material);
}

function meshObject(mesh) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(decode(mesh.positions, Float32Array), 3));
  geometry.setIndex(new THREE.BufferAttribute(decode(mesh.indices, Uint32Array), 1));
  geometry.computeVertexNormals();
  // Pushed back in depth so that the surface points lying on it stay visible.
  const material = new THREE.MeshLambertMaterial({
    color: kMeshColor,
    side: THREE.DoubleSide,
    polygonOffset: true,
    polygonOffsetFactor: 1,
    polygonOffsetUnits: 1,
    transparent: true,
    opacity: 0.85,
  });
  return new THREE.Mesh(geometry, material);
}

function pointsObject(xyz, confidence, size, color) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(xyz, 3));
  const material = new THREE.PointsMaterial({ size, sizeAttenuation: true });
  if (confidence) {
    const colors = new Float32Array(xyz.length);
    for (let i = 0; i < confidence.length; ++i) viridis(confidence[i], colors, 3 * i);
    geometry.setAttribute('color', new THREE.BufferAttribute(colors, 3));
    material.vertexColors = true;
  } else {
    material.color = new THREE.Color(color);
  }
  return new THREE.Points(geometry, material);
}

function trajectoryObject(xyz) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(xyz, 3));
  return new THREE.Line(geometry, new THREE.LineBasicMaterial({ color: kTrajectoryColor }));
}

class Viewer {
  constructor(container, views) {
    this.container = container;
    this.views = views;
    this.canvasHost = container.querySelector('.viewer-canvas');
    this.status = container.querySelector('.viewer-status');
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio);
    this.renderer.setClearColor(kClearColor);
    this.canvasHost.appendChild(this.renderer.domElement);
    this.camera = new THREE.PerspectiveCamera(50, 1, 0.05, 5000);
    this.camera.up.set(0, 0, 1);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener('change', () => this.render());
    this.scene = new THREE.Scene();
    this.scene.add(new THREE.AmbientLight(0xffffff, 1.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.8);
    sun.position.set(0.4, -0.6, 1);
    this.scene.add(sun);
    this.layers = {};
    this.bindControls();
    new ResizeObserver(() => this.resize()).observe(this.canvasHost);
    this.resize();
  }

  bindControls() {
    const select = this.container.querySelector('select.viewer-view');
    if (this.views.length > 1) {
      for (const [i, view] of this.views.entries()) select.add(new Option(view.label, String(i)));
      select.addEventListener('change', () => this.show(Number(select.value)).catch(fail));
    } else {
      select.hidden = true;
    }
    for (const box of this.container.querySelectorAll('input[data-layer]')) {
      box.addEventListener('change', () => {
        const layer = this.layers[box.dataset.layer];
        if (layer) layer.visible = box.checked;
        this.render();
      });
    }
    const size = this.container.querySelector('input.viewer-point-size');
    size.addEventListener('input', () => {
      for (const name of ['surface', 'lowConfidence']) {
        const layer = this.layers[name];
        if (layer) layer.material.size = this.pointSize * Number(size.value);
      }
      this.render();
    });
    this.sizeSlider = size;
  }

  resize() {
    const { clientWidth: width, clientHeight: height } = this.canvasHost;
    if (width === 0 || height === 0) return;
    this.renderer.setSize(width, height);
    this.camera.aspect = width / height;
    this.camera.updateProjectionMatrix();
    this.render();
  }

  async show(index) {
    const view = this.views[index];
    // A later choice made while this view's scripts load wins.
    const request = (this.request = (this.request || 0) + 1);
    this.status.textContent = `loading ${view.label} ...`;
    const [run, mesh] = await Promise.all([
      viewData(view.key, view.data),
      view.mesh ? viewData(view.mesh_key, view.mesh) : Promise.resolve(null),
    ]);
    if (request !== this.request) return;
    for (const object of Object.values(this.layers)) {
      this.scene.remove(object);
      object.geometry.dispose();
      object.material.dispose();
    }
    const min = new THREE.Vector3(...run.box_min);
    const max = new THREE.Vector3(...run.box_max);
    const diagonal = max.distanceTo(min);
    this.pointSize = diagonal / 400;
    const sizeFactor = Number(this.sizeSlider.value);
    const lowConfidence = decode(run.low_confidence_xyz, Float32Array);
    const layers = {
      box: boxEdges([[...run.box_min, ...run.box_max]], kBoxColor, 1),
      sectors: run.sectors.length ? boxEdges(run.sectors, kSectorColor, 0.35) : null,
      trajectory: trajectoryObject(decode(run.trajectory, Float32Array)),
      surface: pointsObject(
        decode(run.surface_xyz, Float32Array),
        decode(run.surface_confidence, Float32Array),
        this.pointSize * sizeFactor,
      ),
      lowConfidence: lowConfidence.length
        ? pointsObject(lowConfidence, null, 2 * this.pointSize * sizeFactor, kLowConfidenceColor)
        : null,
      mesh: mesh ? meshObject(mesh) : null,
    };
    this.layers = Object.fromEntries(Object.entries(layers).filter(([, object]) => object));
    for (const box of this.container.querySelectorAll('input[data-layer]')) {
      const layer = this.layers[box.dataset.layer];
      box.disabled = !layer;
      if (layer) layer.visible = box.checked;
    }
    for (const object of Object.values(this.layers)) this.scene.add(object);
    const center = min.clone().add(max).multiplyScalar(0.5);
    this.controls.target.copy(center);
    this.camera.position.copy(center).add(new THREE.Vector3(0.5, -0.85, 0.55).multiplyScalar(diagonal));
    this.camera.near = diagonal / 1000;
    this.camera.far = diagonal * 20;
    this.camera.updateProjectionMatrix();
    this.controls.update();
    this.render();
    this.status.textContent = view.caption;
    document.documentElement.dataset.viewerView = String(index);
  }

  render() {
    this.renderer.render(this.scene, this.camera);
  }
}

function fail(error) {
  document.documentElement.dataset.viewerReady = 'error';
  const status = document.querySelector('#viewer .viewer-status');
  if (status) status.textContent = `viewer error: ${error.message}`;
  console.error(`surfscout viewer: ${error.stack || error}`);
}

window.addEventListener('DOMContentLoaded', () => {
  const container = document.getElementById('viewer');
  const views = window.SURFSCOUT_VIEWS || [];
  if (!container || views.length === 0) return;
  try {
    const viewer = new Viewer(container, views);
    viewer
      .show(0)
      .then(() => {
        document.documentElement.dataset.viewerReady = '1';
      })
      .catch(fail);
  } catch (error) {
    fail(error);
  }
});
