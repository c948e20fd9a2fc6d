// The 3D page of `intentbody view` (tools/view_page.h writes it): the avatar(s) of a replay in
// three.js, played at their own rate. No network: three.js and the data are in the page.
//   data: {title, fps, t0, names[J], parents[J], tracks: [{name, color, frames: [[x,y,z]*J per frame]}],
//          markers: [[hx,hy,hz, lx,ly,lz, rx,ry,rz, flags] per frame] | null,
//          error_cm: [per frame] | null (the first track against the second), mpjpe_cm: number | null}
// URL hash: #frame=N shows frame N paused (for headless renders); #play=0 starts paused;
// #export=FROM,TO,STEP,W,H draws frames FROM..TO (inclusive) every STEP at W x H pixels (whatever
// the window's size), each with the title, legend, time and error readout drawn in, and writes them as PNG data URLs, one a line, into
// <pre id="export"> (intentbody view --out X.gif|X.mp4 reads them with --dump-dom).
// When rendered, document.body gets data-ready="1" and a <pre id="probe"> with what the tests
// check: each joint's screen position and whether a drawn (non-background) pixel is there. Live,
// "probe" is written at the 5th body received and "probe-later" at the 40th.
export async function start(THREE, data) {
  const J = data.names.length;
  // Live (intentbody view --live): one body at a time, from the server's event stream; the first
  // stream shown until another is chosen.
  // Guide (intentbody calibrate --guide): the target track plays from the start time the server's
  // events give, with its captions; the markers are the user's tracked headset and controllers.
  if (data.live && !data.guide) data.tracks = [{name: 'live', color: '#4aa3ff', frames: [new Array(3 * J).fill(0)]}];
  if (data.live) data.markers = [[0, 0, 0, 0, 0, 0, 0, 0, 0, 0]];
  const nFrames = data.tracks.length ? data.tracks[0].frames.length : (data.markers || []).length;
  const canvas = document.getElementById('view');
  const renderer = new THREE.WebGLRenderer({canvas, antialias: true, preserveDrawingBuffer: true});
  renderer.setPixelRatio(1);
  const scene = new THREE.Scene();
  const background = new THREE.Color(0x20232a);
  scene.background = background;
  scene.add(new THREE.HemisphereLight(0xffffff, 0x404050, 2.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.5);
  sun.position.set(2, 4, 3);
  scene.add(sun);
  const grid = new THREE.GridHelper(6, 12, 0x707888, 0x3a3f4a);
  scene.add(grid);

  // The camera orbits a target point: drag to turn, wheel to zoom, shift-drag to pan.
  const camera = new THREE.PerspectiveCamera(45, 1, 0.05, 100);
  const orbit = {yaw: 0.5, pitch: 0.25, dist: 3.6, target: new THREE.Vector3(0, 0.9, 0)};
  function placeCamera() {
    const c = Math.cos(orbit.pitch);
    camera.position.set(orbit.target.x + orbit.dist * c * Math.sin(orbit.yaw), orbit.target.y + orbit.dist * Math.sin(orbit.pitch),
                        orbit.target.z + orbit.dist * c * Math.cos(orbit.yaw));
    camera.lookAt(orbit.target);
  }
  let drag = null;
  canvas.addEventListener('pointerdown', (e) => { drag = {x: e.clientX, y: e.clientY, pan: e.shiftKey}; });
  window.addEventListener('pointerup', () => { drag = null; });
  window.addEventListener('pointermove', (e) => {
    if (!drag) return hover(e);
    const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    drag.x = e.clientX; drag.y = e.clientY;
    if (drag.pan) {
      const right = new THREE.Vector3().setFromMatrixColumn(camera.matrix, 0), up = new THREE.Vector3().setFromMatrixColumn(camera.matrix, 1);
      orbit.target.addScaledVector(right, -dx * 0.003 * orbit.dist).addScaledVector(up, dy * 0.003 * orbit.dist);
    } else {
      orbit.yaw -= dx * 0.008;
      orbit.pitch = Math.max(-1.4, Math.min(1.4, orbit.pitch + dy * 0.008));
    }
    placeCamera();
  });
  canvas.addEventListener('wheel', (e) => { orbit.dist = Math.max(0.5, Math.min(20, orbit.dist * Math.exp(e.deltaY * 0.001))); placeCamera(); e.preventDefault(); }, {passive: false});

  // One avatar per track: a sphere per joint, a cylinder per bone.
  const jointGeo = new THREE.SphereGeometry(0.028, 12, 8), boneGeo = new THREE.CylinderGeometry(0.014, 0.014, 1, 8);
  boneGeo.translate(0, 0.5, 0);
  const avatars = data.tracks.map((track) => {
    const color = new THREE.Color(track.color);
    const joints = [], bones = [];
    for (let j = 0; j < J; ++j) {
      const m = new THREE.Mesh(jointGeo, new THREE.MeshStandardMaterial({color, roughness: 0.6}));
      m.userData.joint = data.names[j];
      m.userData.track = track.name;
      scene.add(m);
      joints.push(m);
      if (data.parents[j] >= 0) {
        const b = new THREE.Mesh(boneGeo, new THREE.MeshStandardMaterial({color, roughness: 0.7, transparent: true, opacity: 0.85}));
        scene.add(b);
        bones.push([b, j, data.parents[j]]);
      }
    }
    return {track, joints, bones, color};
  });
  // The tracked headset (green box) and controllers (orange).
  const markerMeshes = data.markers ? [new THREE.BoxGeometry(0.16, 0.09, 0.1), new THREE.BoxGeometry(0.05, 0.05, 0.12), new THREE.BoxGeometry(0.05, 0.05, 0.12)]
      .map((g, k) => { const m = new THREE.Mesh(g, new THREE.MeshStandardMaterial({color: k ? 0xff9a2e : 0x36d27a})); scene.add(m); return m; }) : [];

  const up = new THREE.Vector3(0, 1, 0), dir = new THREE.Vector3(), quat = new THREE.Quaternion();
  const worst = 15;  // cm: joints of the first track are coloured from its colour (0 cm) to red (this)
  function show(f) {
    for (const a of avatars) {
      const p = a.track.frames[f];
      for (let j = 0; j < J; ++j) a.joints[j].position.set(p[3 * j], p[3 * j + 1], p[3 * j + 2]);
      for (const [b, j, k] of a.bones) {
        b.position.copy(a.joints[k].position);
        dir.subVectors(a.joints[j].position, a.joints[k].position);
        const len = dir.length();
        b.scale.set(1, Math.max(len, 1e-4), 1);
        b.quaternion.copy(quat.setFromUnitVectors(up, dir.normalize()));
      }
    }
    if (data.joint_error_cm && avatars.length) {
      const e = data.joint_error_cm[f], red = new THREE.Color(0xff3030);
      for (let j = 0; j < J; ++j) avatars[0].joints[j].material.color.copy(avatars[0].color).lerp(red, Math.min(1, e[j] / worst));
    }
    if (data.markers) {
      const m = data.markers[data.live ? 0 : f];
      for (let k = 0; k < 3; ++k) {
        markerMeshes[k].position.set(m[3 * k], m[3 * k + 1], m[3 * k + 2]);
        markerMeshes[k].visible = ((m[9] >> k) & 1) === 1;
      }
    }
    document.getElementById('time').textContent = `t = ${(f / data.fps).toFixed(2)} s  frame ${f + 1} / ${nFrames}`;
    document.getElementById('err').textContent = data.error_cm ? `error ${data.error_cm[f].toFixed(2)} cm (clip MPJPE ${data.mpjpe_cm.toFixed(2)} cm)` : '';
    slider.value = String(f);
    drawCurve(f);
  }

  // Timeline: a slider and, with an error, its curve.
  const slider = document.getElementById('scrub');
  slider.max = String(Math.max(0, nFrames - 1));
  const curve = document.getElementById('curve'), cc = curve.getContext('2d');
  function drawCurve(f) {
    cc.clearRect(0, 0, curve.width, curve.height);
    if (!data.error_cm) return;
    const top = Math.max(1, ...data.error_cm);
    cc.strokeStyle = '#ff8a65';
    cc.beginPath();
    data.error_cm.forEach((e, i) => { const x = i / Math.max(1, nFrames - 1) * curve.width, y = curve.height - e / top * (curve.height - 4) - 2; i ? cc.lineTo(x, y) : cc.moveTo(x, y); });
    cc.stroke();
    cc.fillStyle = '#fff';
    cc.fillRect(f / Math.max(1, nFrames - 1) * curve.width - 1, 0, 2, curve.height);
  }

  // Hover: the joint under the pointer, named.
  const ray = new THREE.Raycaster(), ndc = new THREE.Vector2(), label = document.getElementById('hover');
  function hover(e) {
    const r = canvas.getBoundingClientRect();
    ndc.set((e.clientX - r.left) / r.width * 2 - 1, -((e.clientY - r.top) / r.height) * 2 + 1);
    ray.setFromCamera(ndc, camera);
    const hit = ray.intersectObjects(avatars.flatMap((a) => a.joints))[0];
    label.textContent = hit ? `${hit.object.userData.joint} (${hit.object.userData.track})` : '';
    label.style.left = `${e.clientX + 12}px`;
    label.style.top = `${e.clientY + 12}px`;
  }

  function resize() {
    const w = window.innerWidth, h = window.innerHeight - document.getElementById('bar').offsetHeight;
    renderer.setSize(w, h, false);
    canvas.style.width = `${w}px`;
    canvas.style.height = `${h}px`;
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
  }
  window.addEventListener('resize', resize);

  const hash = new URLSearchParams(location.hash.slice(1));
  if (hash.has('export')) document.getElementById('bar').style.display = 'none';
  let frame = Math.min(nFrames - 1, Math.max(0, parseInt(hash.get('frame') || '0', 10) || 0));
  let playing = !hash.has('frame') && hash.get('play') !== '0';
  let speed = 1, clock = 0, last = performance.now(), fpsCount = 0, fpsT = last;
  const playBtn = document.getElementById('play'), speedSel = document.getElementById('speed');
  playBtn.onclick = () => { playing = !playing; playBtn.textContent = playing ? 'pause' : 'play'; };
  playBtn.textContent = playing ? 'pause' : 'play';
  speedSel.onchange = () => { speed = parseFloat(speedSel.value); };
  slider.oninput = () => { frame = parseInt(slider.value, 10); clock = frame / data.fps; show(frame); };
  document.getElementById('title').textContent = data.title;
  document.getElementById('legend').innerHTML = data.tracks.map((t) => `<span style="color:${t.color}">&#9679; ${t.name}</span>`).join(' ') +
      (data.markers ? ' <span style="color:#36d27a">&#9632; headset</span> <span style="color:#ff9a2e">&#9632; controllers</span>' : '');

  // Frame the first body.
  if (avatars.length) {
    const p = avatars[0].track.frames[frame];
    orbit.target.set(p[0], Math.max(0.5, p[1]), p[2]);
  }
  resize();
  placeCamera();
  clock = frame / data.fps;
  show(frame);
  renderer.render(scene, camera);
  writeProbe();
  if (hash.has('export')) exportFrames(...hash.get('export').split(',').map((v) => parseInt(v, 10)));
  document.body.dataset.ready = '1';

  // Live: every event updates its stream; the chosen one is drawn.
  const live = {streams: new Map(), chosen: null, received: 0, rateT: performance.now(), rateN: 0, rate: 0, latency: 0};
  if (data.live) {
    document.getElementById('bar').style.display = 'none';
    const pick = document.createElement('select');
    pick.id = 'stream';
    document.getElementById('top').appendChild(pick);
    pick.style.pointerEvents = 'auto';
    pick.onchange = () => { live.chosen = pick.value; };
    const events = new EventSource('/events');
    events.onmessage = (m) => {
      const b = JSON.parse(m.data);
      if (b.guide) { guide.state = b.guide; return; }
      if (!live.streams.has(b.stream)) {
        const o = document.createElement('option');
        o.value = o.textContent = b.stream;
        pick.appendChild(o);
        if (live.chosen === null) live.chosen = b.stream;
      }
      live.streams.set(b.stream, b);
      if (b.stream !== live.chosen) return;
      ++live.received;
      ++live.rateN;
      live.latency = Date.now() / 1000 - b.sent;
      data.markers[0] = [...b.tracked, b.flags];
      if (data.guide) return;  // the loop draws the target and these markers
      data.tracks[0].frames[0] = b.p;
      if (live.received === 1 && !data.guide) { orbit.target.set(b.p[0], Math.max(0.5, b.p[1]), b.p[2]); placeCamera(); }
      show(0);
      const now = performance.now();
      if (now - live.rateT > 1000) { live.rate = live.rateN / ((now - live.rateT) / 1000); live.rateN = 0; live.rateT = now; }
      document.getElementById('time').textContent = '';
      document.getElementById('err').textContent = `stream ${b.stream} (${live.streams.size} in all), ${b.seated ? 'seated-intent' : 'standing-direct'}, ` +
          `${live.rate.toFixed(0)} bodies/s, latency ${(live.latency * 1000).toFixed(1)} ms, body ${b.seq}`;
      renderer.render(scene, camera);
      if (live.received === 5 || live.received === 40) {
        frame = b.seq;
        writeProbe(live.received === 5 ? 'probe' : 'probe-later');
        document.body.dataset.live = String(live.received);
      }
    };
  }

  const guide = {state: null, caption: document.getElementById('caption')};
  if (data.guide) playing = false;
  function guideFrame() {
    const g = guide.state;
    if (!g || g.start === null) {
      guide.caption.textContent = 'waiting for your app: start it with "live_view": true in the layer config';
      return;
    }
    const f = Math.floor((Date.now() / 1000 - g.start) * data.fps);
    if (f >= nFrames) {
      guide.caption.textContent = 'done: the model is being adapted to you';
      return;
    }
    frame = Math.max(0, f);
    show(frame);
    const c = data.captions.find((x) => frame >= x.from && frame < x.to);
    const left = c ? Math.ceil((c.to - frame) / data.fps) : 0;
    guide.caption.textContent = !c ? '' : c.countdown ? (c.from === 0 ? `${c.text} (${left})` : `next: ${c.text.replace(/_/g, ' ')} in ${left}`)
                                                    : `now: ${c.text.replace(/_/g, ' ')}`;
    document.getElementById('err').textContent = `${g.samples} samples from your app`;
  }

  function loop(now) {
    const dt = (now - last) / 1000;
    last = now;
    if (data.guide) guideFrame();
    if (playing && nFrames > 1) {
      clock = (clock + dt * speed) % (nFrames / data.fps);
      const f = Math.min(nFrames - 1, Math.floor(clock * data.fps));
      if (f !== frame) { frame = f; show(frame); }
    }
    renderer.render(scene, camera);
    if (++fpsCount >= 30) {
      document.getElementById('fps').textContent = `${(fpsCount / ((now - fpsT) / 1000)).toFixed(0)} fps`;
      fpsCount = 0;
      fpsT = now;
    }
    requestAnimationFrame(loop);
  }
  requestAnimationFrame(loop);

  // Export: every frame of the range drawn and composed with the page's readouts into one picture.
  function exportFrames(from, to, step, width, height) {
    if (width > 0 && height > 0) {
      renderer.setSize(width, height, false);
      camera.aspect = width / height;
      camera.updateProjectionMatrix();
    }
    const w = canvas.width, h = canvas.height, out = document.createElement('canvas');
    out.width = w;
    out.height = h;
    const c = out.getContext('2d'), text = (id) => document.getElementById(id).textContent, urls = [];
    const lo = Math.max(0, from || 0), hi = Math.min(nFrames - 1, Number.isFinite(to) ? to : nFrames - 1);
    for (let f = lo; f <= hi; f += Math.max(1, step || 1)) {
      frame = f;
      show(f);
      renderer.render(scene, camera);
      c.drawImage(canvas, 0, 0);
      c.font = 'bold 15px sans-serif';
      c.fillStyle = '#e8e8e8';
      c.fillText(data.title, 10, 20);
      c.font = '13px sans-serif';
      let x = 10;
      for (const t of data.tracks) {
        c.fillStyle = t.color;
        c.fillText(`\u25cf ${t.name}`, x, 38);
        x += c.measureText(`\u25cf ${t.name}`).width + 12;
      }
      c.fillStyle = '#e8e8e8';
      c.fillText(text('err'), 10, 56);
      c.fillText(text('time'), 10, h - 10);
      if (data.error_cm) c.drawImage(curve, 0, h - 70, w, 48);
      urls.push(out.toDataURL('image/png'));
    }
    document.getElementById('export').textContent = urls.join('\n');
  }

  // What the browser tests read (--dump-dom): per joint of every track, its pixel and whether
  // that pixel differs from the background (the avatar is drawn there).
  function writeProbe(id = 'probe') {
    const gl = renderer.getContext(), w = gl.drawingBufferWidth, h = gl.drawingBufferHeight, px = new Uint8Array(4);
    const bg = [background.r * 255, background.g * 255, background.b * 255];
    const lines = [`frame ${frame}`, `size ${w} ${h}`];
    if (data.error_cm) lines.push(`mpjpe_cm ${data.mpjpe_cm.toFixed(4)} mean_error_cm ${(data.error_cm.reduce((a, b) => a + b, 0) / data.error_cm.length).toFixed(4)}`);
    for (const a of avatars)
      for (let j = 0; j < J; ++j) {
        const v = a.joints[j].position.clone().project(camera);
        const x = Math.round((v.x + 1) / 2 * w), y = Math.round((v.y + 1) / 2 * h);
        let drawn = 0;
        if (x >= 0 && x < w && y >= 0 && y < h) {
          gl.readPixels(x, y, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
          drawn = Math.abs(px[0] - bg[0]) + Math.abs(px[1] - bg[1]) + Math.abs(px[2] - bg[2]) > 30 ? 1 : 0;
        }
        lines.push(`joint ${a.track.name} ${data.names[j]} ${x} ${h - 1 - y} ${drawn}`);
      }
    document.getElementById(id).textContent = lines.join('\n');
  }
}
