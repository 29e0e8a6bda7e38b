// SPDX-License-Identifier: Apache-2.0
// The next-best-view viewer (docs/viewer.md): draws window.NBV_DATA with three.js r111 (Debian's
// libjs-three, global THREE). World frame: metres, z up. Everything a test needs to check is kept
// in #nbv-status as JSON: readiness, errors, what was drawn and the selected candidate's numbers.
(function () {
  'use strict';

  const status = {
    ready: false, errors: [], warnings: [], candidates: 0, kept_frusta: 0, rejected_frusta: 0,
    episodes: 0, steps: 0, step: 0, rig_path_points: 0, selected: null, load_ms: 0, entities: 0, selected_entity: null,
  };
  function publishStatus() {
    document.getElementById('nbv-status').textContent = JSON.stringify(status);
  }
  // Script errors, failed loads (capture phase sees <script> and <img> errors) and console.error.
  window.addEventListener('error', function (event) {
    const source = event.target && (event.target.src || event.target.href);
    status.errors.push(String(event.message || ('failed to load ' + source)));
    publishStatus();
  }, true);
  const consoleError = console.error.bind(console);
  console.error = function () {
    status.errors.push(Array.prototype.join.call(arguments, ' '));
    publishStatus();
    consoleError.apply(null, arguments);
  };
  const consoleWarn = console.warn.bind(console);
  console.warn = function () {
    status.warnings.push(Array.prototype.join.call(arguments, ' '));
    consoleWarn.apply(null, arguments);
  };

  function decode(base64) {
    const text = atob(base64);
    const bytes = new Uint8Array(text.length);
    for (let i = 0; i < text.length; ++i) bytes[i] = text.charCodeAt(i);
    return bytes.buffer;
  }
  const float32 = (base64) => new Float32Array(decode(base64));
  const uint32 = (base64) => new Uint32Array(decode(base64));
  const matrix = (rowMajor) => new THREE.Matrix4().set.apply(new THREE.Matrix4(), rowMajor);
  const position = (rowMajor) => new THREE.Vector3(rowMajor[3], rowMajor[7], rowMajor[11]);
  const format = (value, digits) => (value === undefined || value === null) ? '-' :
    (typeof value === 'number' ? Number(value.toPrecision(digits || 6)).toString() : String(value));

  // Blue (low) to red (high), the convention of the project's PNG figures.
  // A candidate's name for people: its shell draw, and for a kept one its place among the kept
  // candidates, the number next_view_listener and the labels' order use ("#80 (kept 45)").
  function candidateName(c) {
    return '#' + c.shell_index + (c.kept ? ' (kept ' + c.kept_index + ')' : '');
  }

  function ramp(t) {
    const clamped = Math.min(1, Math.max(0, isFinite(t) ? t : 0));
    return new THREE.Color().setHSL(0.66 * (1 - clamped), 0.9, 0.5);
  }
  function range(values) {
    let lo = Infinity, hi = -Infinity;
    for (const v of values) { if (v < lo) lo = v; if (v > hi) hi = v; }
    return lo <= hi ? [lo, hi] : [0, 1];
  }

  const data = window.NBV_DATA;
  document.getElementById('title').textContent = data.title;
  const container = document.getElementById('view');
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(0xf4f4f4);
  container.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  const camera = new THREE.PerspectiveCamera(50, 1, 0.02, 1000);
  camera.up.set(0, 0, 1);
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  scene.add(new THREE.AmbientLight(0xffffff, 0.65));
  const sun = new THREE.DirectionalLight(0xffffff, 0.55);
  sun.position.set(2, 3, 5);
  scene.add(sun);

  // --- Mesh -------------------------------------------------------------------------------
  const meshGeometry = new THREE.BufferGeometry();
  meshGeometry.setAttribute('position', new THREE.BufferAttribute(float32(data.mesh.positions), 3));
  meshGeometry.setIndex(new THREE.BufferAttribute(uint32(data.mesh.indices), 1));
  meshGeometry.computeVertexNormals();
  const meshMaterial = new THREE.MeshLambertMaterial({
    color: 0xb8b8b8, side: THREE.DoubleSide, transparent: true, opacity: 0.35, depthWrite: false,
  });
  const mesh = new THREE.Mesh(meshGeometry, meshMaterial);
  scene.add(mesh);

  // --- P_t --------------------------------------------------------------------------------
  const pointPositions = float32(data.points.positions);
  const invDistStd = float32(data.points.inv_dist_std);
  const pointGeometry = new THREE.BufferGeometry();
  pointGeometry.setAttribute('position', new THREE.BufferAttribute(pointPositions, 3));
  const pointColours = new Float32Array(pointPositions.length);
  pointGeometry.setAttribute('color', new THREE.BufferAttribute(pointColours, 3));
  const points = new THREE.Points(pointGeometry, new THREE.PointsMaterial({
    size: 3, sizeAttenuation: false, vertexColors: THREE.VertexColors,
  }));
  scene.add(points);
  function colourPoints(mode) {
    const values = [];
    for (let i = 0; i < invDistStd.length; ++i) {
      values.push(mode === 'height' ? pointPositions[3 * i + 2] : invDistStd[i]);
    }
    const [lo, hi] = range(values);
    values.forEach(function (v, i) {
      const c = ramp((v - lo) / Math.max(hi - lo, 1e-9));
      pointColours.set([c.r, c.g, c.b], 3 * i);
    });
    pointGeometry.attributes.color.needsUpdate = true;
  }
  colourPoints('height');

  // --- Rig path ---------------------------------------------------------------------------
  const rig = new THREE.Group();
  if (data.T_world_rig.length > 0) {
    const path = new THREE.BufferGeometry().setFromPoints(data.T_world_rig.map(position));
    rig.add(new THREE.Line(path, new THREE.LineBasicMaterial({ color: 0x202020 })));
    for (const pose of data.T_world_rig) {
      const dot = new THREE.Mesh(new THREE.SphereBufferGeometry(0.025, 8, 6),
                                 new THREE.MeshBasicMaterial({ color: 0x202020 }));
      dot.position.copy(position(pose));
      rig.add(dot);
    }
  }
  scene.add(rig);

  // --- Candidates -------------------------------------------------------------------------
  // A frustum in the camera frame (x right, y down, z forward) through the image corners.
  function frustumGeometry(depth) {
    const cam = data.camera;
    const corner = (u, v) => new THREE.Vector3((u - cam.cx) / cam.fx * depth, (v - cam.cy) / cam.fy * depth, depth);
    const apex = new THREE.Vector3(0, 0, 0);
    const c = [corner(-0.5, -0.5), corner(cam.width - 0.5, -0.5),
               corner(cam.width - 0.5, cam.height - 0.5), corner(-0.5, cam.height - 0.5)];
    const lines = new THREE.BufferGeometry().setFromPoints([
      apex, c[0], apex, c[1], apex, c[2], apex, c[3], c[0], c[1], c[1], c[2], c[2], c[3], c[3], c[0],
      // A tick on the top edge shows which way is up in the image.
      c[0].clone().lerp(c[1], 0.4), c[0].clone().lerp(c[1], 0.5).add(new THREE.Vector3(0, -0.3 * depth, 0)),
      c[0].clone().lerp(c[1], 0.5).add(new THREE.Vector3(0, -0.3 * depth, 0)), c[0].clone().lerp(c[1], 0.6)]);
    const faces = new THREE.BufferGeometry().setFromPoints([
      apex, c[0], c[1], apex, c[1], c[2], apex, c[2], c[3], apex, c[3], c[0], c[0], c[1], c[2], c[0], c[2], c[3]]);
    return { lines: lines, faces: faces };
  }
  const candidateShape = data.camera.fx > 0 ? frustumGeometry(0.22) : null;
  const pickMaterial = new THREE.MeshBasicMaterial({
    transparent: true, opacity: 0, depthWrite: false, side: THREE.DoubleSide,
  });
  const candidates = data.candidates;
  const kept = candidates.filter((c) => c.kept);
  const hasVin = kept.some((c) => c.vin_expected_score !== undefined);
  let oracleBest = null, vinPick = null;
  for (const c of kept) {
    if (c.valid && (oracleBest === null || c.rri > oracleBest.rri)) oracleBest = c;
    if (c.shell_index === data.vin_pick) vinPick = c;
  }
  const candidateGroup = new THREE.Group(), rejectedGroup = new THREE.Group();
  const pickables = [];
  const frusta = new Map();  // shell index -> {group, material}
  for (const c of candidates) {
    if (!candidateShape) break;
    const group = new THREE.Group();
    group.matrixAutoUpdate = false;
    group.matrix.copy(matrix(c.T_world_cam));
    const material = new THREE.LineBasicMaterial({ color: c.kept ? 0x3060ff : 0x9a9a9a });
    group.add(new THREE.LineSegments(candidateShape.lines, material));
    const picker = new THREE.Mesh(candidateShape.faces, pickMaterial);
    picker.userData.shellIndex = c.shell_index;
    group.add(picker);
    pickables.push(picker);
    for (const [marked, colour] of [[oracleBest, 0xd4a000], [vinPick, 0x00a040]]) {
      if (marked !== c) continue;
      const ring = new THREE.Mesh(new THREE.SphereBufferGeometry(marked === vinPick && vinPick === oracleBest ? 0.05 : 0.04, 12, 8),
                                  new THREE.MeshBasicMaterial({ color: colour, transparent: true, opacity: 0.8 }));
      group.add(ring);
    }
    (c.kept ? candidateGroup : rejectedGroup).add(group);
    frusta.set(c.shell_index, { group: group, material: material, candidate: c });
    if (c.kept) status.kept_frusta += 1; else status.rejected_frusta += 1;
  }
  status.candidates = candidates.length;
  scene.add(candidateGroup, rejectedGroup);

  // --- Entities (docs/entities.md) --------------------------------------------------------
  // Each box as edges in its object frame, with a transparent shape to click; a click selects the
  // entity and colours the candidates by its RRI_e (where the labels have it).
  const entities = data.entities || [];
  const entityGroup = new THREE.Group();
  const entityPickables = [];
  const entityMaterials = [];
  entities.forEach(function (e, index) {
    const size = [0, 1, 2].map((k) => e.max[k] - e.min[k]);
    const box = new THREE.BoxBufferGeometry(size[0], size[1], size[2]);
    const material = new THREE.LineBasicMaterial({ color: 0xe07000 });
    const edges = new THREE.LineSegments(new THREE.EdgesGeometry(box), material);
    const picker = new THREE.Mesh(box, pickMaterial);
    picker.userData.entityIndex = index;
    const holder = new THREE.Group();
    holder.matrixAutoUpdate = false;
    holder.matrix.copy(matrix(e.T_world_object).multiply(new THREE.Matrix4().makeTranslation(
      (e.min[0] + e.max[0]) / 2, (e.min[1] + e.max[1]) / 2, (e.min[2] + e.max[2]) / 2)));
    holder.add(edges, picker);
    entityGroup.add(holder);
    entityPickables.push(picker);
    entityMaterials.push(material);
  });
  scene.add(entityGroup);
  status.entities = entities.length;
  const entityName = (e) => (e.uid < 0 ? 'box ' : 'uid ') + e.uid + (e['class'] ? ' (' + e['class'] + ')' : '');
  const entitySelect = document.getElementById('entity-select');
  entities.forEach(function (e, index) {
    const option = document.createElement('option');
    option.value = index;
    option.textContent = entityName(e) + (e.status && e.status !== 'ok' ? ': ' + e.status : '');
    entitySelect.appendChild(option);
  });
  const hasEntityRri = kept.some((c) => (c.entity_rri || []).some((v) => v !== null));
  document.getElementById('colour-entity').disabled = !hasEntityRri;
  entitySelect.disabled = entities.length === 0;
  function selectEntity(index, recolour) {
    if (index < 0 || index >= entities.length) return false;
    entitySelect.value = index;
    entityMaterials.forEach((m, i) => m.color.set(i === index ? 0xff2000 : 0xe07000));
    status.selected_entity = entities[index].uid;
    if (hasEntityRri && recolour !== false) {
      document.getElementById('colour-entity').checked = true;
      colourCandidates('entity');
    }
    publishStatus();
    return true;
  }

  function candidateValue(c, mode) {
    if (mode === 'entity') {
      const value = (c.entity_rri || [])[Number(entitySelect.value)];
      return value === null || value === undefined ? NaN : value;
    }
    return mode === 'vin' ? c.vin_expected_score : c.rri;
  }
  function colourCandidates(mode) {
    const values = kept.filter((c) => c.valid).map((c) => candidateValue(c, mode)).filter((v) => isFinite(v));
    const [lo, hi] = range(values);
    for (const entry of frusta.values()) {
      const c = entry.candidate;
      if (!c.kept) continue;
      const value = candidateValue(c, mode);
      entry.material.color.copy(c.valid && isFinite(value) ? ramp((value - lo) / Math.max(hi - lo, 1e-12))
                                                           : new THREE.Color(0x505050));
    }
    document.getElementById('colour-min').textContent = format(lo, 3);
    document.getElementById('colour-max').textContent = format(hi, 3);
    const ctx = document.getElementById('colour-ramp').getContext('2d');
    for (let x = 0; x < 160; ++x) {
      ctx.fillStyle = '#' + ramp(x / 159).getHexString();
      ctx.fillRect(x, 0, 1, 12);
    }
  }
  document.getElementById('colour-vin').disabled = !hasVin;
  colourCandidates('rri');

  // --- Selection --------------------------------------------------------------------------
  function row(label, field, value) {
    return '<tr><td>' + label + '</td><td data-field="' + field + '">' + format(value) + '</td></tr>';
  }
  function selectCandidate(shellIndex) {
    const entry = frusta.get(shellIndex);
    if (!entry) return false;
    const c = entry.candidate;
    // Scaling the frustum about the camera centre enlarges the selected one in place.
    entry.group.matrix.copy(matrix(c.T_world_cam).multiply(new THREE.Matrix4().makeScale(1.6, 1.6, 1.6)));
    for (const other of frusta.values()) {
      if (other !== entry) other.group.matrix.copy(matrix(other.candidate.T_world_cam));
    }
    let html = '<h2>Candidate ' + candidateName(c) + '</h2><table>' + row('shell index', 'shell_index', c.shell_index);
    if (!c.kept) {
      html += row('rejected', 'rejection', c.rejection);
    } else {
      const fields = [['kept index', 'kept_index'], ['label', 'status'], ['RRI', 'rri'],
                      ['accuracy after (m)', 'accuracy'], ['completeness after (m)', 'completeness'],
                      ['Chamfer after (m)', 'chamfer'], ['|P_q|', 'num_points'], ['hit ratio', 'hit_ratio']];
      if (c.vin_expected_score !== undefined) {
        fields.push(['VIN expected score', 'vin_expected_score'], ['VIN RRI', 'vin_rri']);
      }
      for (const [label, field] of fields) {
        html += row(label, field, c[field]);
      }
      if (data.before) {
        html += row('Chamfer before (m)', 'chamfer_before', data.before.chamfer);
      }
      (c.vin_probabilities || []).forEach(function (p, k) {
        html += row('P(class ' + k + ')', 'vin_p' + k, p);
      });
    }
    html += '</table>';
    if (c.depth && c.depth.png) {
      html += '<div>depth ' + format(c.depth.min_m, 3) + ' to ' + format(c.depth.max_m, 3) +
              ' m (blue near, red far; black: no hit)</div><img alt="depth" src="' + c.depth.png + '">';
    }
    const panel = document.getElementById('selection');
    panel.innerHTML = html;
    // What the panel shows, as text, for tests to compare with the labels.
    status.selected = {};
    for (const cell of panel.querySelectorAll('td[data-field]')) status.selected[cell.dataset.field] = cell.textContent;
    publishStatus();
    return true;
  }

  // --- Rollouts ---------------------------------------------------------------------------
  const palette = [0xd62728, 0x2ca02c, 0x1f77b4, 0xff7f0e, 0x9467bd, 0x8c564b, 0xe377c2, 0x17becf];
  const episodes = data.episodes.map(function (episode, e) {
    const colour = palette[e % palette.length];
    const group = new THREE.Group();
    // A step that backed out of a dead end walked back through way_back before its view.
    const rigPoints = episode.steps.flatMap((s) =>
      (s.way_back || []).map((p) => new THREE.Vector3(p[0], p[1], p[2])).concat([position(s.T_world_rig)]));
    status.rig_path_points += rigPoints.length;
    const rigPath = new THREE.BufferGeometry().setFromPoints(rigPoints);
    const line = new THREE.Line(rigPath, new THREE.LineBasicMaterial({ color: colour }));
    group.add(line);
    const stepObjects = episode.steps.map(function (s) {
      const objects = new THREE.Group();
      const added = float32(s.added_points);
      if (added.length > 0) {
        const geometry = new THREE.BufferGeometry();
        geometry.setAttribute('position', new THREE.BufferAttribute(added, 3));
        objects.add(new THREE.Points(geometry, new THREE.PointsMaterial({ color: colour, size: 2, sizeAttenuation: false })));
      }
      if (s.T_world_cam && candidateShape) {
        const view = new THREE.LineSegments(candidateShape.lines, new THREE.LineBasicMaterial({ color: colour }));
        view.matrixAutoUpdate = false;
        view.matrix.copy(matrix(s.T_world_cam));
        objects.add(view);
      }
      group.add(objects);
      return objects;
    });
    scene.add(group);
    return { episode: episode, colour: colour, group: group, line: line, stepObjects: stepObjects, shown: true };
  });
  status.episodes = episodes.length;
  status.steps = episodes.reduce((m, e) => Math.max(m, e.episode.steps.length - 1), 0);
  document.getElementById('rollout').hidden = episodes.length === 0;
  const policyList = document.getElementById('policies');
  for (const e of episodes) {
    const label = document.createElement('label');
    label.innerHTML = '<input type="checkbox" checked> <span class="swatch" style="background:#' +
                      new THREE.Color(e.colour).getHexString() + '"></span>' + e.episode.policy;
    label.firstChild.addEventListener('change', function (event) { e.shown = event.target.checked; showStep(status.step); });
    policyList.appendChild(label);
  }
  function showStep(k) {
    status.step = k;
    document.getElementById('step-label').textContent = k;
    let table = '<tr><th>policy</th><th>CD (m)</th><th>F@&tau;</th><th>step RRI</th><th>|R<sub>k</sub>|</th></tr>';
    for (const e of episodes) {
      const last = Math.min(k, e.episode.steps.length - 1);
      e.group.visible = e.shown;
      e.line.geometry.setDrawRange(0, last + 1);
      e.stepObjects.forEach(function (objects, i) { objects.visible = i <= last; });
      const s = e.episode.steps[last];
      table += '<tr><td>' + e.episode.policy + (last < k ? ' (ended)' : '') + '</td><td>' + format(s.chamfer, 4) +
               '</td><td>' + format(s.fscore, 3) + '</td><td>' + format(s.rri, 3) + '</td><td>' +
               s.reconstruction_points + '</td></tr>';
    }
    document.getElementById('rollout-table').innerHTML = table;
    publishStatus();
  }
  const stepSlider = document.getElementById('step');
  stepSlider.max = status.steps;
  stepSlider.addEventListener('input', () => showStep(Number(stepSlider.value)));

  // --- Summary and controls ---------------------------------------------------------------
  const summary = ['scene ' + data.scene_id + ', snippet ' + data.snippet_index,
                   (pointPositions.length / 3) + ' points in P<sub>t</sub>, ' + (meshGeometry.index.count / 3) + ' mesh faces shown'];
  if (candidates.length > 0) {
    summary.push(kept.length + ' kept of ' + candidates.length + ' drawn candidates');
    if (oracleBest) summary.push('oracle best: ' + candidateName(oracleBest) + ' (RRI ' + format(oracleBest.rri, 4) + ')');
    if (vinPick) summary.push('VIN pick: ' + candidateName(vinPick) + ' (RRI ' + format(vinPick.rri, 4) + ', model ' + data.vin_model + ')');
  }
  document.getElementById('summary').innerHTML = summary.join('<br>');
  document.getElementById('colouring').hidden = candidates.length === 0;

  const bind = (id, event, handler) => document.getElementById(id).addEventListener(event, handler);
  bind('show-mesh', 'change', (e) => { mesh.visible = e.target.checked; });
  bind('mesh-opacity', 'input', (e) => { meshMaterial.opacity = Number(e.target.value); meshMaterial.depthWrite = meshMaterial.opacity >= 1; });
  bind('show-points', 'change', (e) => { points.visible = e.target.checked; });
  bind('point-colour', 'change', (e) => colourPoints(e.target.value));
  bind('show-rig', 'change', (e) => { rig.visible = e.target.checked; });
  bind('show-candidates', 'change', (e) => { candidateGroup.visible = e.target.checked; });
  bind('show-rejected', 'change', (e) => { rejectedGroup.visible = e.target.checked; });
  bind('show-entities', 'change', (e) => { entityGroup.visible = e.target.checked; });
  bind('entity-select', 'change', (e) => selectEntity(Number(e.target.value)));
  for (const radio of document.querySelectorAll('input[name="candidate-colour"]')) {
    radio.addEventListener('change', (e) => colourCandidates(e.target.value));
  }

  // Picking: a click (not a drag) selects; hovering names the candidate and, when rejected, why.
  const raycaster = new THREE.Raycaster();
  function pick(event) {
    const rect = renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2((event.clientX - rect.left) / rect.width * 2 - 1,
                                  -(event.clientY - rect.top) / rect.height * 2 + 1);
    raycaster.setFromCamera(ndc, camera);
    const visible = pickables.filter((p) => p.parent.parent.visible);
    const hit = raycaster.intersectObjects(visible, false)[0];
    return hit ? frusta.get(hit.object.userData.shellIndex).candidate : null;
  }
  function pickEntity(event) {
    if (!entityGroup.visible) return -1;
    const rect = renderer.domElement.getBoundingClientRect();
    raycaster.setFromCamera(new THREE.Vector2((event.clientX - rect.left) / rect.width * 2 - 1,
                                              -(event.clientY - rect.top) / rect.height * 2 + 1), camera);
    const hit = raycaster.intersectObjects(entityPickables, false)[0];
    return hit ? hit.object.userData.entityIndex : -1;
  }
  let downAt = null;
  renderer.domElement.addEventListener('pointerdown', (e) => { downAt = [e.clientX, e.clientY]; });
  renderer.domElement.addEventListener('pointerup', function (e) {
    if (!downAt || Math.hypot(e.clientX - downAt[0], e.clientY - downAt[1]) > 4) return;
    const c = pick(e);
    if (c && selectCandidate(c.shell_index)) {
      history.replaceState(null, '', '#select=' + c.shell_index);
      return;
    }
    const entity = pickEntity(e);
    if (entity >= 0 && selectEntity(entity)) history.replaceState(null, '', '#entity=' + entities[entity].uid);
  });
  const tooltip = document.getElementById('tooltip');
  renderer.domElement.addEventListener('pointermove', function (e) {
    const c = pick(e);
    tooltip.style.display = c ? 'block' : 'none';
    if (!c) return;
    tooltip.textContent = candidateName(c) + (c.kept ? (c.valid ? ': RRI ' + format(c.rri, 4) : ': ' + c.status)
                                                        : ': rejected (' + c.rejection + ')');
    tooltip.style.left = (e.clientX + 12) + 'px';
    tooltip.style.top = (e.clientY + 12) + 'px';
  });

  // The view starts above the snippet's last rig pose, looking down at an angle over P_t and the
  // candidates (the whole mesh when there is neither).
  const box = new THREE.Box3();
  if (pointPositions.length > 0) box.setFromBufferAttribute(pointGeometry.attributes.position);
  for (const c of candidates) box.expandByPoint(position(c.T_world_cam));
  if (box.isEmpty()) box.setFromBufferAttribute(meshGeometry.attributes.position);
  const centre = data.T_world_rig.length > 0 ? position(data.T_world_rig[data.T_world_rig.length - 1])
                                             : box.getCenter(new THREE.Vector3());
  const size = Math.min(Math.max(box.getSize(new THREE.Vector3()).length(), 2), 12);
  controls.target.copy(centre);
  camera.position.copy(centre).add(new THREE.Vector3(-0.35, -0.5, 0.55).multiplyScalar(size));
  controls.update();

  function resize() {
    const width = container.clientWidth || 800, height = container.clientHeight || 600;
    renderer.setSize(width, height);
    camera.aspect = width / height;
    camera.updateProjectionMatrix();
  }
  window.addEventListener('resize', resize);
  resize();

  // Deep links: #select=<shell index>&step=<k>&entity=<uid>&hide=<layer>,<layer> (mesh, points,
  // rig, candidates, rejected, entities).
  const hash = new URLSearchParams(location.hash.slice(1));
  for (const layer of (hash.get('hide') || '').split(',').filter((name) => name)) {
    const box = document.getElementById('show-' + layer);
    if (!box) { console.warn('unknown layer to hide: ' + layer); continue; }
    box.checked = false;
    box.dispatchEvent(new Event('change'));
  }
  showStep(Math.min(Number(hash.get('step') || status.steps), status.steps));
  stepSlider.value = status.step;
  if (hash.has('select')) selectCandidate(Number(hash.get('select')));
  else if (oracleBest) selectCandidate(oracleBest.shell_index);
  if (hash.has('entity')) {
    const index = entities.findIndex((e) => e.uid === Number(hash.get('entity')));
    if (index < 0 || !selectEntity(index)) console.warn('no entity ' + hash.get('entity'));
  } else if (entities.length > 0) {
    selectEntity(0, false);
  }

  // The first frame is drawn before the page's load event, so a reader that waits for it (a
  // headless browser's --dump-dom) sees the page complete.
  renderer.render(scene, camera);
  status.ready = true;
  status.load_ms = Math.round(performance.now());
  publishStatus();
  function frame() {
    controls.update();
    renderer.render(scene, camera);
    requestAnimationFrame(frame);
  }
  requestAnimationFrame(frame);
})();
