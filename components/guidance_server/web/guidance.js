// SPDX-License-Identifier: Apache-2.0
// The live guidance page: the state guidance_server pushes on /events (Server-Sent Events), drawn
// with three.js; #nbv-state holds what is shown, for tests and scripts.
(function () {
  'use strict';
  const instruction = document.getElementById('instruction');
  const detail = document.getElementById('detail');
  const stateText = document.getElementById('nbv-state');
  const container = document.getElementById('view');

  const renderer = new THREE.WebGLRenderer({antialias: true});
  renderer.setPixelRatio(window.devicePixelRatio);
  renderer.setSize(window.innerWidth, window.innerHeight);
  container.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  const camera = new THREE.PerspectiveCamera(60, window.innerWidth / window.innerHeight, 0.05, 200);
  camera.up.set(0, 0, 1);  // the world is z up (Aria)
  camera.position.set(4, -4, 5);
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  let framed = false;
  const dynamic = new THREE.Group();
  scene.add(dynamic);

  // An RDF camera pose [qw, qx, qy, qz, tx, ty, tz] as a matrix.
  function poseMatrix(qt) {
    const m = new THREE.Matrix4();
    m.compose(new THREE.Vector3(qt[4], qt[5], qt[6]),
              new THREE.Quaternion(qt[1], qt[2], qt[3], qt[0]), new THREE.Vector3(1, 1, 1));
    return m;
  }
  // A small frustum looking along the camera's +z.
  function frustum(qt, color, size) {
    const s = size, d = 1.5 * size;
    const corners = [[-s, -s, d], [s, -s, d], [s, s, d], [-s, s, d]];
    const v = [];
    for (let i = 0; i < 4; ++i) {
      v.push(0, 0, 0, ...corners[i]);
      v.push(...corners[i], ...corners[(i + 1) % 4]);
    }
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(v, 3));
    const lines = new THREE.LineSegments(g, new THREE.LineBasicMaterial({color: color}));
    lines.applyMatrix4(poseMatrix(qt));
    return lines;
  }
  function scoreColor(t) {  // blue (0) to yellow (1)
    t = Math.max(0, Math.min(1, t));
    return new THREE.Color(0.15 + 0.85 * t, 0.25 + 0.65 * t, 0.9 * (1 - t) + 0.1 * t);
  }

  function show(state) {
    stateText.textContent = JSON.stringify({
      scene_id: state.scene_id, snippet_id: state.snippet_id, stale: state.stale,
      status: state.status, best_shell_index: state.best_shell_index});
    instruction.textContent = state.status;
    const r = state.recommendation;
    instruction.className = state.stale ? 'stale' : (r && !r.valid ? 'invalid' : '');
    detail.textContent = r ? ('scene ' + state.scene_id + ', snippet ' + state.snippet_id + ', ' +
                              r.candidates_kept + ' of ' + r.candidates_drawn + ' candidates kept, ' +
                              'model ' + r.model_id + ', latency ' + r.latency_ms.toFixed(0) + ' ms')
                           : '';
    while (dynamic.children.length) dynamic.remove(dynamic.children[0]);
    if (state.points && state.points.length) {
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.Float32BufferAttribute(state.points, 3));
      dynamic.add(new THREE.Points(g, new THREE.PointsMaterial({color: 0x999999, size: 0.02})));
      if (!framed) {
        g.computeBoundingSphere();
        const c = g.boundingSphere.center;
        controls.target.copy(c);
        camera.position.set(c.x + 4, c.y - 4, c.z + 5);
        framed = true;
      }
    }
    if (state.path && state.path.length >= 6) {
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.Float32BufferAttribute(state.path, 3));
      dynamic.add(new THREE.Line(g, new THREE.LineBasicMaterial({color: 0x33cc66})));
    }
    if (state.camera) dynamic.add(frustum(state.camera, 0xffffff, 0.12));
    const scores = (state.candidates || []).map(c => c.score).filter(s => s !== null);
    const lo = scores.length ? Math.min(...scores) : 0, hi = scores.length ? Math.max(...scores) : 1;
    for (const c of state.candidates || []) {
      const best = c.shell_index === state.best_shell_index && !state.stale;
      const t = c.score === null ? 0 : (c.score - lo) / Math.max(hi - lo, 1e-6);
      dynamic.add(frustum(c.qt, best ? 0xff2222 : scoreColor(t), best ? 0.18 : 0.07));
    }
  }

  const source = new EventSource('events');
  source.onmessage = function (event) { show(JSON.parse(event.data)); };
  source.onerror = function () {  // EventSource reconnects by itself
    instruction.textContent = 'stale: the guidance server is unreachable (reconnecting...)';
    instruction.className = 'stale';
    stateText.textContent = JSON.stringify({stale: true, status: instruction.textContent,
                                            best_shell_index: -1});
  };
  window.addEventListener('resize', function () {
    camera.aspect = window.innerWidth / window.innerHeight;
    camera.updateProjectionMatrix();
    renderer.setSize(window.innerWidth, window.innerHeight);
  });
  (function animate() {
    requestAnimationFrame(animate);
    controls.update();
    renderer.render(scene, camera);
  })();
})();
