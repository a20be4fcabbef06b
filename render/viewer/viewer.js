// The explora trial viewer: draws the embedded trial (viewer_data.h, docs/viewer.md) on a canvas
// with the 2D renderer's palette and symbols. Plain script, no framework, no build step.
'use strict';
(function () {
  const FORMAT = 'explora-viewer', VERSION = 1;
  const $ = (id) => document.getElementById(id);
  const api = { ready: false, error: null, drawn: null };
  window.explora = api;

  function fail(message) {
    api.error = message;
    const e = $('error');
    e.textContent = message;
    e.hidden = false;
    $('viewer').hidden = true;
  }

  let D;
  try {
    D = JSON.parse($('explora-data').textContent);
  } catch (e) {
    return fail('The trial data in this page cannot be read: ' + e.message);
  }
  if (!D || D.format !== FORMAT) return fail('This page holds no explora viewer data (format "' + (D && D.format) + '").');
  if (D.version !== VERSION)
    return fail('This page holds viewer data of format version ' + D.version + '; this viewer reads version ' + VERSION +
                ' only. Write the page again with the explora that recorded the trial (explora view).');

  const S = D.style, steps = D.steps, N = steps.step.length, R = D.robots.length;
  const robotColour = (r) => S.robots[r % S.robots.length];
  const MSG = [];  // MESSAGE events by kept-step index (the messages sent since the previous kept step)
  const events = D.events.map((e, i) => ({ seq: i, step: e[0], robot: e[1], type: e[2], data: e[3] }));

  // index of the last kept step <= step (0 when before the first)
  function indexOfStep(step) {
    let lo = 0, hi = N - 1;
    if (step <= steps.step[0]) return 0;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (steps.step[mid] <= step) lo = mid; else hi = mid - 1;
    }
    return lo;
  }
  for (let i = 0; i < N; ++i) MSG.push([]);
  for (const e of events) if (e.type === 'MESSAGE') MSG[Math.min(N - 1, indexOfStepAfter(e.step))].push(e);
  // index of the first kept step >= step: where a message sent in between is first drawn
  function indexOfStepAfter(step) {
    const i = indexOfStep(step);
    return steps.step[i] >= step ? i : i + 1;
  }

  // ---- state
  const layerDefs = [
    ['grid', 'occupancy grid (nearest snapshot)', S.free],
    ['frontiers', 'frontiers', S.frontier],
    ['walls', 'true walls', S.wall],
    ['true_landmarks', 'true landmarks', S.true_landmark],
    ['estimated_landmarks', 'estimated landmarks (final map), 3\u03c3', S.estimated_landmark],
    ['association', 'association errors', '#e00000'],
    ['true_paths', 'true paths', robotColour(0)],
    ['estimated_paths', 'estimated paths (dashed)', robotColour(0)],
    ['true_poses', 'true poses', robotColour(0)],
    ['estimated_poses', 'estimated poses (dashed)', robotColour(0)],
    ['covariance', 'pose covariance, 3\u03c3', robotColour(0)],
    ['goals', 'goals and planned paths', robotColour(0)],
    ['camera', 'camera view cones', robotColour(0)],
    ['comms', 'messages sent (links)', '#555555'],
    ['comms_range', 'communication range', '#555555'],
  ];
  const layers = {};
  for (const [name] of layerDefs) layers[name] = true;
  let index = 0, playing = false, follow = -1;

  // ---- geometry
  const map = $('map'), mctx = map.getContext('2d');
  const curves = $('curves'), cctx = curves.getContext('2d');
  let T = null;  // world -> canvas: { ppm, ox, oy } with x' = ox + x * ppm, y' = oy - y * ppm

  function fitCanvas(c) {
    const dpr = window.devicePixelRatio || 1, r = c.getBoundingClientRect();
    const w = Math.max(1, Math.round(r.width * dpr)), h = Math.max(1, Math.round(r.height * dpr));
    if (c.width !== w || c.height !== h) { c.width = w; c.height = h; return true; }
    return false;
  }
  function transformFor(w, h) {
    const v = D.world.view, pad = 0.02 * Math.min(w, h);
    let ppm = Math.min((w - 2 * pad) / (v[2] - v[0]), (h - 2 * pad) / (v[3] - v[1]));
    let cx = 0.5 * (v[0] + v[2]), cy = 0.5 * (v[1] + v[3]);
    if (follow >= 0) {
      // a window of a third of the building around the followed robot's true pose
      ppm *= 3;
      cx = D.robots[follow].tx[index];
      cy = D.robots[follow].ty[index];
    }
    return { ppm, ox: 0.5 * w - cx * ppm, oy: 0.5 * h + cy * ppm };
  }
  const X = (x) => T.ox + x * T.ppm, Y = (y) => T.oy - y * T.ppm;

  // the 3-sigma ellipse of [[a, b], [b, c]] at (x, y); false when degenerate
  function ellipse(ctx, x, y, a, b, c) {
    if (![a, b, c].every(Number.isFinite)) return false;
    const tr = 0.5 * (a + c), d = Math.sqrt(Math.max(0, 0.25 * (a - c) * (a - c) + b * b));
    const l1 = Math.max(0, tr + d), l2 = Math.max(0, tr - d);
    if (l1 < 1e-12) return false;
    const angle = Math.abs(b) < 1e-18 ? (a >= c ? 0 : Math.PI / 2) : Math.atan2(l1 - a, b);
    ctx.moveTo(X(x) + Math.max(3 * Math.sqrt(l1) * T.ppm, 0.1) * Math.cos(-angle), Y(y) + Math.max(3 * Math.sqrt(l1) * T.ppm, 0.1) * Math.sin(-angle));
    ctx.ellipse(X(x), Y(y), Math.max(3 * Math.sqrt(l1) * T.ppm, 0.1), Math.max(3 * Math.sqrt(l2) * T.ppm, 0.1), -angle, 0, 2 * Math.PI);
    return true;
  }
  function footprint(ctx, x, y, th) {
    const f = D.robot.footprint, c = Math.cos(th), s = Math.sin(th);
    for (let i = 0; i < f.length; i += 2) {
      const px = x + c * f[i] - s * f[i + 1], py = y + s * f[i] + c * f[i + 1];
      if (i === 0) ctx.moveTo(X(px), Y(py)); else ctx.lineTo(X(px), Y(py));
    }
    ctx.closePath();
  }
  // distance along a ray to the nearest wall segment, at most max
  const walls = D.world.walls;
  function castRay(ox, oy, a, max) {
    const dx = Math.cos(a), dy = Math.sin(a);
    let best = max;
    for (let i = 0; i < walls.length; i += 4) {
      const ex = walls[i + 2] - walls[i], ey = walls[i + 3] - walls[i + 1];
      const den = dx * ey - dy * ex;
      if (Math.abs(den) < 1e-12) continue;
      const wx = walls[i] - ox, wy = walls[i + 1] - oy;
      const t = (wx * ey - wy * ex) / den, u = (wx * dy - wy * dx) / den;
      if (t >= 0 && t < best && u >= 0 && u <= 1) best = t;
    }
    return best;
  }

  // ---- the grid snapshots, decoded on first use into one-pixel-per-cell canvases
  const gridCache = new Map(), GRID_CACHE_BYTES = 64e6;  // two RGBA pictures a snapshot
  let cachedBytes = 0;
  function gridImages(g) {
    if (gridCache.has(g)) return gridCache.get(g);
    const G = D.grids[g], w = G.width, h = G.height;
    const cells = document.createElement('canvas'), front = document.createElement('canvas');
    cells.width = front.width = w;
    cells.height = front.height = h;
    // rows kept bottom-up as the store has them (the drawing flips them): a run of cells is then
    // one contiguous fill of 32-bit pixels
    const img = new ImageData(w, h), fimg = new ImageData(w, h);
    const px = new Uint32Array(img.data.buffer), fpx = new Uint32Array(fimg.data.buffer);
    const packed = (c) => {
      const v = [1, 3, 5].map((k) => parseInt(c.substr(k, 2), 16));
      const bytes = new Uint8ClampedArray([v[0], v[1], v[2], 255]);
      return new Uint32Array(bytes.buffer)[0];
    };
    const colours = [S.unknown, S.free, S.occupied].map(packed), frontierColour = packed(S.frontier);
    let cell = 0;
    for (const run of G.runs) {
      const state = run % 3, end = Math.min(w * h, cell + (run - state) / 3);
      px.fill(colours[state], cell, end);
      cell = end;
    }
    let at = 0;
    for (const d of G.frontier) {
      at += d;
      fpx[at] = frontierColour;
    }
    cells.getContext('2d').putImageData(img, 0, 0);
    front.getContext('2d').putImageData(fimg, 0, 0);
    const out = { cells, front, G, frontierCount: G.frontier.length, bytes: 8 * w * h };
    // bounded memory: the oldest decoded go first
    while (gridCache.size && cachedBytes + out.bytes > GRID_CACHE_BYTES) {
      const [oldest, im] = gridCache.entries().next().value;
      cachedBytes -= im.bytes;
      gridCache.delete(oldest);
    }
    gridCache.set(g, out);
    cachedBytes += out.bytes;
    return out;
  }
  // after the first frame, the snapshots are decoded one per idle moment while the cache has room,
  // so that the first scrub through the trial does not decode them one per few frames
  function warmGridCache(g) {
    if (g >= D.grids.length || cachedBytes + 8 * D.grids[g].width * D.grids[g].height > GRID_CACHE_BYTES) return;
    gridImages(g);
    (window.requestIdleCallback || setTimeout)(() => warmGridCache(g + 1));
  }

  const trueLm = new Map(D.world.landmarks.map((l) => [l[0], l]));
  let staticLayer = null, background = null;
  // a layer drawn off screen; the previous one's canvas is cleared and reused when of that size
  // (a new canvas per grid snapshot would be an allocation every few frames while scrubbing)
  function offscreen(w, h, key, previous) {
    let canvas = previous && previous.canvas;
    if (canvas && canvas.width === w && canvas.height === h) canvas.getContext('2d').clearRect(0, 0, w, h);
    else { canvas = document.createElement('canvas'); canvas.width = w; canvas.height = h; }
    const ctx = canvas.getContext('2d');
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.lineCap = ctx.lineJoin = 'round';
    return { key, canvas, ctx, counts: {} };
  }
  // the first kept step drawn with each grid snapshot: snapshots only move forward with the steps,
  // so the paths up to there are the same for every step that shows the snapshot
  const firstIndexOfGrid = new Map();
  steps.grid.forEach((g, i) => { if (!firstIndexOfGrid.has(g)) firstIndexOfGrid.set(g, i); });
  function drawStatic(ctx, count, scale, lw) {
    const stroke = strokeOn(ctx);
    for (const name of ['walls', 'true_landmarks', 'association', 'estimated_landmarks']) count[name] = 0;
    if (layers.walls) {
      ctx.beginPath();
      for (const p of D.world.polygons) {
        for (let i = 0; i < p.length; i += 2) i ? ctx.lineTo(X(p[i]), Y(p[i + 1])) : ctx.moveTo(X(p[i]), Y(p[i + 1]));
        ctx.closePath();
      }
      ctx.globalAlpha = 0.35; ctx.fillStyle = S.wall; ctx.fill(); ctx.globalAlpha = 1;
      ctx.beginPath();
      for (let i = 0; i < walls.length; i += 4) { ctx.moveTo(X(walls[i]), Y(walls[i + 1])); ctx.lineTo(X(walls[i + 2]), Y(walls[i + 3])); }
      stroke(S.wall, S.wall_width * scale * 1.4);
      count.walls = walls.length / 4;
    }
    const mr = S.marker_size * scale * 1.4;
    if (layers.true_landmarks) {
      ctx.beginPath();
      for (const [, x, y] of D.world.landmarks) { ctx.moveTo(X(x) + mr, Y(y)); ctx.arc(X(x), Y(y), mr, 0, 2 * Math.PI); }
      ctx.fillStyle = S.true_landmark; ctx.fill();
      count.true_landmarks = D.world.landmarks.length;
    }

    if (layers.association) {
      // each estimate joined to the true landmark it was created from; a wrong one ringed in red
      ctx.beginPath();
      for (const m of D.landmark_estimates) {
        const t = trueLm.get(m.true_id);
        if (t) { ctx.moveTo(X(m.x), Y(m.y)); ctx.lineTo(X(t[1]), Y(t[2])); }
      }
      stroke(S.estimated_landmark, Math.max(1, 0.5 * lw));
      ctx.beginPath();
      for (const m of D.landmark_estimates) {
        if (!m.association) continue;
        ctx.moveTo(X(m.x) + 3 * mr, Y(m.y)); ctx.arc(X(m.x), Y(m.y), 3 * mr, 0, 2 * Math.PI);
        ++count.association;
      }
      stroke('#e00000', Math.max(1.5, lw));
    }
    if (layers.estimated_landmarks) {
      ctx.beginPath();
      for (const m of D.landmark_estimates) ellipse(ctx, m.x, m.y, m.cov[0], m.cov[1], m.cov[2]);
      ctx.globalAlpha = 0.8; stroke(S.estimated_landmark, Math.max(1, 0.6 * lw)); ctx.globalAlpha = 1;
      ctx.beginPath();
      const s = mr * 1.2;
      for (const m of D.landmark_estimates) {
        ctx.moveTo(X(m.x) - s, Y(m.y)); ctx.lineTo(X(m.x) + s, Y(m.y)); ctx.moveTo(X(m.x), Y(m.y) - s); ctx.lineTo(X(m.x), Y(m.y) + s);
      }
      stroke(S.estimated_landmark, Math.max(1, 0.8 * lw));
      count.estimated_landmarks = D.landmark_estimates.length;
    }
  }
  function strokeOn(ctx) {
    return (colour, width, dash) => {
      ctx.strokeStyle = colour; ctx.lineWidth = width; ctx.setLineDash(dash || []); ctx.stroke(); ctx.setLineDash([]);
    };
  }

  // the true and estimated paths from kept step `from` to `to`, counted per robot in `count`.
  // Points less than a pixel from the last one drawn add nothing but rasterising cost, and so do
  // round joins on thousands of short segments
  function drawPaths(ctx, from, to, count, scale, lw) {
    const stroke = strokeOn(ctx);
    ctx.lineJoin = 'bevel';
    for (let r = 0; r < R; ++r) {
      const b = D.robots[r], colour = robotColour(r);
      const path = (xs, ys) => {
        ctx.beginPath();
        let lx = 0, ly = 0;
        for (let i = from; i <= to && i < xs.length; ++i) {
          const x = X(xs[i]), y = Y(ys[i]);
          if (i === from) ctx.moveTo(x, y);
          else if (i === to || Math.abs(x - lx) + Math.abs(y - ly) >= 1.5) ctx.lineTo(x, y);
          else continue;
          lx = x; ly = y;
        }
      };
      if (layers.true_paths) { path(b.tx, b.ty); ctx.globalAlpha = 0.9; stroke(colour, lw); ctx.globalAlpha = 1; ++count.true_paths; }
      if (layers.estimated_paths) { path(b.ex, b.ey); ctx.globalAlpha = 0.9; stroke(colour, lw, [5 * scale * 1.4, 3.5 * scale * 1.4]); ctx.globalAlpha = 1; ++count.estimated_paths; }
    }
    ctx.lineJoin = 'round';
  }

  // ---- drawing one frame
  // the canvases' sizes follow the layout only on resize: reading it every frame would force a
  // layout per frame while scrubbing
  let sizeDirty = true;
  function draw() {
    if (sizeDirty) {
      fitCanvas(map);
      fitCanvas(curves);
      curveImage = null;
      sizeDirty = false;
    }
    const w = map.width, h = map.height, ctx = mctx, scale = Math.max(h, 1) / 720;
    const lw = S.line_width * scale * 1.4, count = {};
    for (const [name] of layerDefs) count[name] = 0;
    T = transformFor(w, h);
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = S.background;
    ctx.fillRect(0, 0, w, h);
    ctx.lineCap = ctx.lineJoin = 'round';
    const stroke = strokeOn(ctx);

    // the background (grid snapshot, frontiers, walls, landmarks, the final map, and the paths up
    // to the snapshot's first step) changes only with the snapshot, the layers or the view: while
    // the team view stays, it is one cached picture, and the part without the grid and the paths
    // another, so that scrubbing costs one copy and the paths since the snapshot a frame
    const g = steps.grid[index];
    let pathsFrom = 0;
    const paintGrid = (c, counts) => {
      counts.grid = counts.frontiers = 0;
      if (g < 0 || !(layers.grid || layers.frontiers)) return;
      const im = gridImages(g), G = im.G;
      c.imageSmoothingEnabled = false;
      // the images hold row 0 (the bottom of the world) first: drawn flipped about their bottom edge
      const width = G.width * G.resolution * T.ppm, height = G.height * G.resolution * T.ppm;
      c.save();
      c.translate(X(G.origin[0]), Y(G.origin[1]));
      c.scale(1, -1);
      if (layers.grid) { c.drawImage(im.cells, 0, 0, width, height); counts.grid = 1; }
      if (layers.frontiers) { c.drawImage(im.front, 0, 0, width, height); counts.frontiers = im.frontierCount; }
      c.restore();
    };
    if (follow >= 0) {
      paintGrid(ctx, count);
      drawStatic(ctx, count, scale, lw);
    } else {
      const view = [w, h, T.ppm, T.ox, T.oy].join();
      const staticKey = [view, layers.walls, layers.true_landmarks, layers.association, layers.estimated_landmarks].join();
      if (!staticLayer || staticLayer.key !== staticKey) {
        staticLayer = offscreen(w, h, staticKey, staticLayer);
        drawStatic(staticLayer.ctx, staticLayer.counts, scale, lw);
      }
      pathsFrom = firstIndexOfGrid.get(g);
      const key = [staticKey, g, layers.grid, layers.frontiers, layers.true_paths, layers.estimated_paths].join();
      if (!background || background.key !== key) {
        background = offscreen(w, h, key, background);
        paintGrid(background.ctx, background.counts);
        background.ctx.drawImage(staticLayer.canvas, 0, 0);
        drawPaths(background.ctx, 0, pathsFrom, {}, scale, lw);
        Object.assign(background.counts, staticLayer.counts);
      }
      ctx.drawImage(background.canvas, 0, 0);
      Object.assign(count, background.counts);
    }
    // under the cones and the robots, where the background's part of them is
    drawPaths(ctx, follow >= 0 ? 0 : pathsFrom, index, count, scale, lw);

    if (layers.camera) {
      // the opening of the image out to its range, cut by the walls: a fan of rays (as the renderer)
      const c = D.camera, rays = 32;
      for (let r = 0; r < R; ++r) {
        const b = D.robots[r], x = b.tx[index], y = b.ty[index], th = b.tt[index];
        if (x === undefined) continue;
        const cx = x + Math.cos(th) * c.offset[0] - Math.sin(th) * c.offset[1], cy = y + Math.sin(th) * c.offset[0] + Math.cos(th) * c.offset[1];
        ctx.beginPath();
        ctx.moveTo(X(cx), Y(cy));
        for (let i = 0; i <= rays; ++i) {
          const a = th - c.half_fov + 2 * c.half_fov * i / rays, d = castRay(cx, cy, a, c.range);
          ctx.lineTo(X(cx + d * Math.cos(a)), Y(cy + d * Math.sin(a)));
        }
        ctx.closePath();
        ctx.globalAlpha = S.fov_alpha; ctx.fillStyle = robotColour(r); ctx.fill(); ctx.globalAlpha = 1;
        ++count.camera;
      }
    }
    if (layers.comms_range && D.comms.range > 0) {
      for (let r = 0; r < R; ++r) {
        ctx.beginPath();
        ctx.arc(X(D.robots[r].tx[index]), Y(D.robots[r].ty[index]), D.comms.range * T.ppm, 0, 2 * Math.PI);
        ctx.globalAlpha = 0.5; stroke(robotColour(r), Math.max(1, 0.6 * lw), [2, 4]); ctx.globalAlpha = 1;
        ++count.comms_range;
      }
    }
    if (layers.comms) {
      // from the sender to each receiver; dashed where the range drops it
      for (const e of MSG[index]) {
        const from = e.robot, to = e.data && Number.isInteger(e.data.to) ? e.data.to : -1;
        if (from < 0 || from >= R) continue;
        const fx = D.robots[from].tx[index], fy = D.robots[from].ty[index];
        for (let r = 0; r < R; ++r) {
          if (r === from || (to >= 0 && r !== to)) continue;
          const tx = D.robots[r].tx[index], ty = D.robots[r].ty[index];
          const out = D.comms.range > 0 && Math.hypot(tx - fx, ty - fy) > D.comms.range;
          ctx.beginPath(); ctx.moveTo(X(fx), Y(fy)); ctx.lineTo(X(tx), Y(ty));
          stroke(robotColour(from), Math.max(1, 0.8 * lw), out ? [4, 4] : []);
          ++count.comms;
        }
      }
    }

    if (layers.goals) {
      for (let r = 0; r < R; ++r) {
        const b = D.robots[r], gx = b.gx[index], gy = b.gy[index];
        if (gx === null || gx === undefined) continue;
        const colour = robotColour(r), p = b.plan[index];
        if (p >= 0 && D.plans[r][p].path.length) {
          const q = D.plans[r][p].path;
          ctx.beginPath();
          for (let i = 0; i < q.length; i += 2) i ? ctx.lineTo(X(q[i]), Y(q[i + 1])) : ctx.moveTo(X(q[i]), Y(q[i + 1]));
          ctx.globalAlpha = 0.8; stroke(colour, lw, [1.5 * scale * 1.4, 1.05 * scale * 1.4]); ctx.globalAlpha = 1;
        }
        const s = 6 * scale * 1.4;
        ctx.beginPath();
        ctx.moveTo(X(gx) - s, Y(gy) - s); ctx.lineTo(X(gx) + s, Y(gy) + s); ctx.moveTo(X(gx) - s, Y(gy) + s); ctx.lineTo(X(gx) + s, Y(gy) - s);
        stroke(colour, 1.5 * lw);
        ++count.goals;
      }
    }
    // robots: the estimate dashed with its 3-sigma ellipse, the true pose filled with its heading
    const poses = [];
    for (let r = 0; r < R; ++r) {
      const b = D.robots[r], colour = robotColour(r);
      poses.push({ robot: r, true: [b.tx[index], b.ty[index], b.tt[index]], estimated: [b.ex[index], b.ey[index], b.et[index]] });
      if (layers.estimated_poses) {
        ctx.beginPath(); footprint(ctx, b.ex[index], b.ey[index], b.et[index]); stroke(colour, lw, [3 * scale * 1.4, 2.1 * scale * 1.4]);
        ++count.estimated_poses;
      }
      if (layers.covariance) {
        ctx.beginPath();
        if (ellipse(ctx, b.ex[index], b.ey[index], b.cxx[index], b.cxy[index], b.cyy[index])) { stroke(colour, Math.max(1, 0.7 * lw)); ++count.covariance; }
      }
      if (layers.true_poses) {
        const x = b.tx[index], y = b.ty[index], th = b.tt[index], reach = D.robot.radius * 1.3;
        ctx.beginPath(); footprint(ctx, x, y, th); ctx.fillStyle = colour; ctx.fill(); stroke(S.text, Math.max(1, 0.6 * lw));
        ctx.beginPath(); ctx.moveTo(X(x), Y(y)); ctx.lineTo(X(x + reach * Math.cos(th)), Y(y + reach * Math.sin(th))); stroke(S.text, lw);
        ++count.true_poses;
      }
    }
    api.drawn = { index, step: steps.step[index], follow, poses, layers: count };
    drawCurvesCursor();
    showStep(poses);
  }

  // ---- curves under the map: explored fraction, errors, NEES; drawn once, the cursor per frame
  const poseError = new Float64Array(N);
  for (let i = 0; i < N; ++i) {
    let sum = 0, n = 0;
    for (const b of D.robots) {
      // null: a NaN the store held
      if ([b.ex[i], b.ey[i], b.tx[i], b.ty[i]].some((v) => v === null || v === undefined)) continue;
      sum += Math.hypot(b.ex[i] - b.tx[i], b.ey[i] - b.ty[i]);
      ++n;
    }
    poseError[i] = n ? sum / n : NaN;
  }
  const neesPerDof = steps.nees.map((v, i) => (steps.nees_dof[i] > 0 ? v / steps.nees_dof[i] * 3 : NaN));
  const mapError = D.metrics && Number.isFinite(D.metrics.map_error_rms_m) ? D.metrics.map_error_rms_m : NaN;
  const panels = [
    { label: 'explored fraction', values: steps.explored, max: 1, colour: S.frontier },
    { label: 'mean pose error [m] (map error rms: final only)', values: poseError, colour: robotColour(0), final: mapError, finalColour: S.estimated_landmark },
    { label: 'pose NEES per robot (3 dof; 95% band 0.22-9.35)', values: neesPerDof, colour: robotColour(1), band: [0.216, 9.348] },
  ];
  let curveImage = null;
  const plotX = (i, w) => 50 + (N > 1 ? i / (N - 1) : 0) * (w - 60);
  function drawCurves() {
    const w = curves.width, h = curves.height, ph = h / panels.length, dpr = window.devicePixelRatio || 1;
    curveImage = document.createElement('canvas');
    curveImage.width = w; curveImage.height = h;
    const ctx = curveImage.getContext('2d');
    ctx.fillStyle = '#ffffff'; ctx.fillRect(0, 0, w, h);
    ctx.font = (11 * dpr) + 'px "DejaVu Sans", sans-serif';
    panels.forEach((p, k) => {
      const top = k * ph + 4 * dpr, bottom = (k + 1) * ph - 4 * dpr;
      const finite = Array.from(p.values).filter(Number.isFinite).sort((a, b) => a - b);
      let max = p.max || (finite.length ? finite[Math.floor(0.99 * (finite.length - 1))] * 1.15 : 1);
      if (Number.isFinite(p.final)) max = Math.max(max, p.final * 1.15);
      if (!(max > 0)) max = 1;
      const py = (v) => bottom - Math.min(v, max) / max * (bottom - top);
      ctx.strokeStyle = '#dddddd'; ctx.lineWidth = 1; ctx.strokeRect(50, top, w - 60, bottom - top);
      if (p.band) {
        ctx.fillStyle = 'rgba(30,132,73,0.10)';
        ctx.fillRect(50, py(p.band[1]), w - 60, py(p.band[0]) - py(p.band[1]));
      }
      ctx.beginPath();
      let pen = false;
      for (let i = 0; i < N; ++i) {
        const v = p.values[i];
        if (!Number.isFinite(v)) { pen = false; continue; }
        pen ? ctx.lineTo(plotX(i, w), py(v)) : ctx.moveTo(plotX(i, w), py(v));
        pen = true;
      }
      ctx.strokeStyle = p.colour; ctx.lineWidth = 1.5 * dpr; ctx.stroke();
      if (Number.isFinite(p.final)) {
        ctx.beginPath(); ctx.arc(plotX(N - 1, w), py(p.final), 4 * dpr, 0, 2 * Math.PI); ctx.fillStyle = p.finalColour; ctx.fill();
      }
      ctx.fillStyle = '#111111';
      ctx.fillText(p.label + (finite.length ? '' : ': not recorded'), 56, top + 12 * dpr);
      ctx.fillText(max.toPrecision(3), 2, top + 10 * dpr);
      ctx.fillText('0', 2, bottom);
    });
  }
  function drawCurvesCursor() {
    if (!curveImage) drawCurves();
    cctx.drawImage(curveImage, 0, 0);
    const x = plotX(index, curves.width);
    cctx.beginPath(); cctx.moveTo(x, 0); cctx.lineTo(x, curves.height);
    cctx.strokeStyle = '#c0392b'; cctx.lineWidth = 1.5 * (window.devicePixelRatio || 1); cctx.stroke();
  }
  curves.addEventListener('click', (ev) => {
    const r = curves.getBoundingClientRect(), w = curves.width, x = (ev.clientX - r.left) * (w / r.width);
    setIndex(Math.round((x - 50) / (w - 60) * (N - 1)));
  });

  // ---- the event log around the cursor
  const eventList = $('events');
  const types = [...new Set(events.map((e) => e.type))].sort();
  for (const t of types) $('event-type').add(new Option(t, t));
  let shownRows = '';
  function summary(e) {
    const d = e.data;
    if (d === null || typeof d !== 'object') return String(d);
    const round = (k, v) => (typeof v === 'number' ? +v.toPrecision(4) : v);
    const text = Object.entries(d).map(([k, v]) => k + ' ' + JSON.stringify(v, round)).join(', ');
    return text.length > 120 ? text.slice(0, 117) + '...' : text;
  }
  // while the cursor moves fast (scrubbing, playing) the list is rebuilt at most every 150 ms and
  // once more when it stops: a new list a frame means a layout a frame, for text nobody can read
  let lastRebuild = -Infinity, pendingRebuild = 0;
  function showEvents(now) {
    const win = +$('event-window').value, type = $('event-type').value, step = steps.step[index];
    const lo = win < 0 ? -Infinity : step - win, hi = win < 0 ? Infinity : step + win;
    const rows = events.filter((e) => e.step >= lo && e.step <= hi && (!type || e.type === type));
    // the same rows as drawn: move the highlight only (no new elements, no new layout)
    const key = [type, rows.length, rows.length && rows[0].seq, rows.length && rows[rows.length - 1].seq].join();
    if (key === shownRows) {
      for (const li of eventList.children) li.classList.toggle('now', li.dataset.step !== undefined && +li.dataset.step === step);
      return;
    }
    const t = performance.now();
    if (now !== true && t - lastRebuild < 150) {
      if (!pendingRebuild) pendingRebuild = setTimeout(() => { pendingRebuild = 0; showEvents(true); }, 150);
      return;
    }
    lastRebuild = t;
    shownRows = key;
    const frag = document.createDocumentFragment(), limit = 200;
    for (const e of rows.slice(0, limit)) {
      const li = document.createElement('li');
      li.textContent = 'step ' + e.step + ' \u00b7 ' + (e.robot < 0 ? 'team' : 'robot ' + e.robot) + ' \u00b7 ' + e.type + ': ' + summary(e);
      li.dataset.step = e.step;
      if (e.step === step) li.className = 'now';
      frag.appendChild(li);
    }
    if (rows.length > limit) {
      const li = document.createElement('li');
      li.className = 'more';
      li.textContent = (rows.length - limit) + ' more: narrow the window or pick a type';
      frag.appendChild(li);
    }
    if (!rows.length) frag.appendChild(Object.assign(document.createElement('li'), { className: 'more', textContent: 'no events here' }));
    eventList.replaceChildren(frag);
  }
  eventList.addEventListener('click', (ev) => {
    const li = ev.target.closest('li');
    if (li && li.dataset.step !== undefined) setIndex(indexOfStepAfter(+li.dataset.step));
  });
  $('event-window').addEventListener('change', () => showEvents(true));
  $('event-type').addEventListener('change', () => showEvents(true));

  // ---- readouts, controls, playback
  const f3 = (v) => (Number.isFinite(v) ? v.toFixed(3) : 'n/a');
  function showStep(poses) {
    const step = steps.step[index], b = D.robots[Math.max(follow, 0)];
    $('slider').value = index;
    $('stepinfo').textContent = 'step ' + step + ' of ' + steps.step[N - 1] + ' \u00b7 t = ' + steps.time[index].toFixed(1) + ' s \u00b7 explored ' +
      (100 * steps.explored[index]).toFixed(1) + ' %';
    $('readout').textContent = poses.map((p) => 'robot ' + p.robot + ': true (' + p.true.map(f3).join(', ') + ')  estimated (' +
      p.estimated.map(f3).join(', ') + ')  ' + D.behaviours[D.robots[p.robot].behaviour[index]]).join('\n') +
      (b && b.collided[index] ? '\n(collided this step)' : '');
    showEvents();
  }
  function setIndex(i) {
    index = Math.max(0, Math.min(N - 1, i | 0));
    draw();
  }
  api.setIndex = setIndex;
  api.setStep = (step) => setIndex(indexOfStep(step));
  api.setLayer = (name, on) => { layers[name] = on; const box = document.querySelector('input[data-layer="' + name + '"]'); if (box) box.checked = on; draw(); };
  api.layerNames = layerDefs.map((l) => l[0]);
  api.data = D;

  function setPlaying(on) {
    playing = on && N > 1;
    if (playing && index >= N - 1) index = 0;
    $('play').innerHTML = playing ? '&#10073;&#10073; pause' : '&#9654; play';
    $('play').setAttribute('aria-pressed', playing);
    if (playing) { last = null; requestAnimationFrame(tick); }
  }
  api.playing = () => playing;
  let last = null, carry = 0;
  function tick(now) {
    if (!playing) return;
    if (last !== null) {
      // the speed is in recorded steps per second; a decimated page advances by kept steps. A
      // frame late by more than 0.25 s (a busy machine, a hidden tab) counts as 0.25 s: no leaps
      carry += Math.min(now - last, 250) / 1000 * +$('speed').value / steps.every;
      const n = Math.floor(carry);
      carry -= n;
      if (n > 0) setIndex(index + n);
      if (index >= N - 1) return setPlaying(false);
    }
    last = now;
    requestAnimationFrame(tick);
  }
  $('play').addEventListener('click', () => setPlaying(!playing));
  $('slider').max = N - 1;
  $('slider').addEventListener('input', (ev) => setIndex(+ev.target.value));
  document.addEventListener('keydown', (ev) => {
    if (ev.target.tagName === 'SELECT') return;
    const k = ev.key, big = ev.shiftKey ? 10 : 1;
    if (k === 'ArrowRight') setIndex(index + big);
    else if (k === 'ArrowLeft') setIndex(index - big);
    else if (k === 'Home') setIndex(0);
    else if (k === 'End') setIndex(N - 1);
    else if (k === ' ' && ev.target.tagName !== 'BUTTON') setPlaying(!playing);
    else return;
    ev.preventDefault();
  });
  const followBox = $('follow');
  for (let r = 0; r < R; ++r) followBox.add(new Option('follow robot ' + r, r));
  followBox.addEventListener('change', () => { follow = +followBox.value; draw(); });

  // layer switches with the renderer's colours as swatches
  const layerBox = $('layers');
  for (const [name, label, colour] of layerDefs) {
    const l = document.createElement('label'), box = document.createElement('input'), sw = document.createElement('span');
    box.type = 'checkbox'; box.checked = true; box.dataset.layer = name;
    box.addEventListener('change', () => { layers[name] = box.checked; draw(); });
    sw.className = 'swatch'; sw.style.background = colour;
    l.append(box, sw, label);
    layerBox.appendChild(l);
  }

  // ---- identity, metrics, what the store does not hold
  const t = D.trial;
  $('title').textContent = t.scenario + ' \u00b7 ' + t.planner + ' \u00b7 SLAM ' + t.slam + ' \u00b7 ' + t.robots + (t.robots === 1 ? ' robot' : ' robots');
  $('identity').textContent = 'trial ' + t.id + ' \u00b7 seed ' + t.seed + ' \u00b7 code ' + t.code_version + ' \u00b7 ' + t.status +
    (t.termination ? ' (' + t.termination + (t.reason ? ': ' + t.reason : '') + ')' : '') + ' \u00b7 recorded ' + t.started_at;
  $('decimation').textContent = steps.every > 1
    ? 'Decimated: every ' + steps.every + 'th of the ' + steps.recorded + ' recorded steps (' + N + ' kept, the last among them).'
    : 'All ' + steps.recorded + ' recorded steps.';
  const mt = $('metrics');
  for (const [k, v] of Object.entries(D.metrics || {})) {
    const row = mt.insertRow(), value = Array.isArray(v) ? v.map((x) => (typeof x === 'number' ? +x.toPrecision(4) : x)).join(', ')
      : typeof v === 'number' ? String(+v.toPrecision(6)) : v === null ? 'n/a' : String(v);
    row.insertCell().textContent = k;
    const c = row.insertCell(); c.textContent = value; c.className = typeof v === 'number' ? 'num' : '';
  }
  $('notes').textContent = 'Not in the store, so not drawn: the estimated landmarks before the end (only the final map is ' +
    'recorded; they are drawn at every step), the map error before the end (only its final value), which messages were ' +
    'delivered (links are the messages sent; dashed: beyond the range).' + (D.comms.range > 0 ? '' : ' Communication range: unlimited.') +
    (D.world.map_cells_not_drawn ? ' Camera cones are cut by the wall segments only, not by the ROS map\'s cells.' : '');

  window.addEventListener('resize', () => { sizeDirty = true; draw(); });
  setIndex(0);
  api.ready = true;
  warmGridCache(0);
})();
