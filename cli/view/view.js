// The page of `sordalen simulate` and `sordalen demo`: plays the runs of view.html's data back
// (proofs/view.md). Plain script, no framework, no network: everything it draws comes from the
// JSON of the element #sordalen-data.
//
// Coordinates: a point (x, y) [m] of a scene is drawn at the SVG pixel (ox + s x, oy − s y), with
// one scale s [px/m] on both axes (equal aspect). The plane's <svg> carries s, ox and oy as
// data-scale, data-ox and data-oy, and each cart's <g> its pose as
// transform="translate(X Y) rotate(−θ in degrees)", so a test reads back what was drawn.
"use strict";

(function () {
  const DATA = JSON.parse(document.getElementById("sordalen-data").textContent);
  const plane = document.getElementById("plane");
  const plots = document.getElementById("plots");
  // The SVG namespace, taken from the document rather than written out.
  const NS = plane.namespaceURI;
  const PALETTE = ["#1f5fa8", "#d1495b", "#2a9d5b", "#8e5ea2", "#e08a1e", "#1a9bb0", "#7a6a3a", "#c2417f"];
  const CART_LENGTH = 24; // px, nose to tail
  const CART_WIDTH = 14; // px
  const PAD = 30; // px around the fitted scene
  const ARROW = 28; // px, a waypoint's heading arrow

  const state = {
    scene: 0,
    run: 0, // the run of the readout
    t: 0,
    playing: false,
    speed: 1,
    view: { s: 1, ox: 0, oy: 0 }, // px/m and the pixel of the scene's (0, 0)
    lastFrame: null,
  };

  // ---------------------------------------------------------------------------------------
  // Small helpers

  function el(name, attrs, parent) {
    const e = document.createElementNS(NS, name);
    for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
    if (parent) parent.appendChild(e);
    return e;
  }

  function text(content, attrs, parent) {
    const e = el("text", attrs, parent);
    e.textContent = content;
    return e;
  }

  /** θ wrapped to (−π, π]. */
  function wrap(theta) {
    const w = theta - 2 * Math.PI * Math.floor((theta + Math.PI) / (2 * Math.PI));
    return w === -Math.PI ? Math.PI : w;
  }

  function fmt(x, digits) {
    if (x === null || x === undefined || !Number.isFinite(x)) return "–";
    const s = x.toFixed(digits);
    return Number(s) === 0 ? (0).toFixed(digits) : s;
  }

  function colour(j) {
    return PALETTE[j % PALETTE.length];
  }

  function scene() {
    return DATA.scenes[state.scene];
  }

  /** The scene's time span [0, T]. */
  function duration(sc) {
    let end = 0;
    for (const r of sc.runs) end = Math.max(end, r.t[r.t.length - 1]);
    return end;
  }

  /** The last kept sample i with t[i] ≤ t (0 before the first). */
  function sampleAt(run, t) {
    const ts = run.t;
    if (t <= ts[0]) return 0;
    let lo = 0;
    let hi = ts.length - 1;
    if (t >= ts[hi]) return hi;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (ts[mid] <= t) lo = mid;
      else hi = mid;
    }
    return lo;
  }

  /**
   * The pose at time t: linear between the kept samples around t (the heading along the shorter
   * turn), and exactly the sample's pose at a sample's time.
   */
  function poseAt(xs, ys, thetas, ts, i, t) {
    if (i + 1 >= ts.length || t <= ts[i] || ts[i + 1] <= ts[i]) {
      return { x: xs[i], y: ys[i], theta: thetas[i] };
    }
    const f = Math.min(1, (t - ts[i]) / (ts[i + 1] - ts[i]));
    return {
      x: xs[i] + f * (xs[i + 1] - xs[i]),
      y: ys[i] + f * (ys[i + 1] - ys[i]),
      theta: wrap(thetas[i] + f * wrap(thetas[i + 1] - thetas[i])),
    };
  }

  /** The waypoints p_1..p_n of a scene as {x, y, theta, eps, v, dwell}. */
  function poses(sc) {
    const ps = sc.waypoints.map((w) => w);
    ps.push({ x: sc.goal[0], y: sc.goal[1], theta: sc.goal[2], v: 0, eps: 0, dwell: 0, goal: true });
    return ps;
  }

  // ---------------------------------------------------------------------------------------
  // The plane: fit, pan and zoom

  function size(svg) {
    const r = svg.getBoundingClientRect();
    return { w: Math.max(r.width, 50), h: Math.max(r.height, 50) };
  }

  /** The scale and offset that fit the scene's path and runs into the plane. */
  function fit() {
    const sc = scene();
    let x0 = Infinity;
    let x1 = -Infinity;
    let y0 = Infinity;
    let y1 = -Infinity;
    const add = (x, y, r) => {
      if (!Number.isFinite(x) || !Number.isFinite(y)) return;
      x0 = Math.min(x0, x - r);
      x1 = Math.max(x1, x + r);
      y0 = Math.min(y0, y - r);
      y1 = Math.max(y1, y + r);
    };
    for (const p of poses(sc)) add(p.x, p.y, p.eps || 0);
    for (const [x, y] of sc.curve) add(x, y, 0);
    for (const r of sc.runs) for (let i = 0; i < r.x.length; i++) add(r.x[i], r.y[i], 0);
    if (!(x1 >= x0)) {
      x0 = -1; x1 = 1; y0 = -1; y1 = 1;
    }
    const span = Math.max(x1 - x0, y1 - y0, 1e-6);
    const { w, h } = size(plane);
    const s = Math.min((w - 2 * PAD) / Math.max(x1 - x0, span * 1e-3), (h - 2 * PAD) / Math.max(y1 - y0, span * 1e-3));
    state.view = { s, ox: w / 2 - s * (x0 + x1) / 2, oy: h / 2 + s * (y0 + y1) / 2 };
  }

  function px(x) { return state.view.ox + state.view.s * x; }
  function py(y) { return state.view.oy - state.view.s * y; }

  function zoomAt(factor, cx, cy) {
    const v = state.view;
    const s = Math.min(Math.max(v.s * factor, 1e-9), 1e12);
    const f = s / v.s;
    state.view = { s, ox: cx - f * (cx - v.ox), oy: cy - f * (cy - v.oy) };
    drawPlane();
  }

  // ---------------------------------------------------------------------------------------
  // The plane: the path, the runs and the carts

  /**
   * The leg from p_{i−1} to p_i: the circle through p_{i−1} tangent to θ_i at p_i (the family 𝒪 of
   * eq. (5) in the frame of p_i), as points; a line when p_{i−1} lies on p_i's heading line.
   */
  function legPoints(from, to) {
    const c = Math.cos(to.theta);
    const s = Math.sin(to.theta);
    const dx = from.x - to.x;
    const dy = from.y - to.y;
    const xe = c * dx + s * dy;
    const ye = -s * dx + c * dy;
    const rho2 = xe * xe + ye * ye;
    if (Math.abs(ye) <= 1e-9 * Math.sqrt(rho2)) return [[from.x, from.y], [to.x, to.y]];
    const r = rho2 / (2 * ye);
    const thetaD = 2 * Math.atan(ye / xe);
    const n = Math.max(8, Math.ceil(Math.abs(thetaD) / 0.05));
    const pts = [];
    for (let k = 0; k <= n; k++) {
      const phi = thetaD * (1 - k / n);
      const lx = r * Math.sin(phi);
      const ly = r * (1 - Math.cos(phi));
      pts.push([to.x + c * lx - s * ly, to.y + s * lx + c * ly]);
    }
    return pts;
  }

  function polyline(points) {
    return points.map(([x, y]) => px(x).toFixed(2) + "," + py(y).toFixed(2)).join(" ");
  }

  /** A cart body pointing along +x, centred on its axle. */
  function cartShape(g, fill, cls) {
    const l = CART_LENGTH / 2;
    const w = CART_WIDTH / 2;
    el("polygon", {
      class: cls,
      points: `${-l},${-w} ${l * 0.45},${-w} ${l},0 ${l * 0.45},${w} ${-l},${w}`,
      fill,
    }, g);
    el("line", { x1: -l * 0.2, y1: -w - 2, x2: -l * 0.2, y2: w + 2, stroke: "#111", "stroke-width": 3 }, g);
  }

  let layers = null;

  function drawPlane() {
    const sc = scene();
    const { w, h } = size(plane);
    plane.setAttribute("viewBox", `0 0 ${w} ${h}`);
    plane.setAttribute("data-scale", String(state.view.s));
    plane.setAttribute("data-ox", String(state.view.ox));
    plane.setAttribute("data-oy", String(state.view.oy));
    plane.replaceChildren();
    layers = {};
    drawGrid(w, h);
    const ps = poses(sc);
    const gPath = el("g", { id: "path" }, plane);
    if (sc.curve.length > 1) el("polyline", { class: "curve", points: polyline(sc.curve) }, gPath);
    // Legs: from the start of each run to p_1 is the run's own; p_{i−1} → p_i is an arc of 𝒪.
    for (let i = 1; i < ps.length; i++) {
      el("polyline", { class: "leg", points: polyline(legPoints(ps[i - 1], ps[i])) }, gPath);
    }
    for (const p of ps) {
      if (p.eps > 0) el("circle", { class: "eps", cx: px(p.x), cy: py(p.y), r: p.eps * state.view.s }, gPath);
    }
    // The runs: the whole trajectory faint, the trail up to now strong.
    const gRuns = el("g", { id: "runs" }, plane);
    layers.trails = sc.runs.map((r, j) => {
      const pts = r.x.map((x, i) => [x, r.y[i]]);
      el("polyline", { class: "run-line", stroke: colour(j), points: polyline(pts) }, gRuns);
      return { el: el("polyline", { class: "trail", stroke: colour(j) }, gRuns), pts: pts.map(([x, y]) => px(x).toFixed(2) + "," + py(y).toFixed(2)) };
    });
    drawMarks(sc, ps);
    // The carts, the readout's run last so that it is on top.
    const gCarts = el("g", { id: "carts" }, plane);
    const order = sc.runs.map((_, j) => j).filter((j) => j !== state.run).concat([state.run]);
    layers.carts = [];
    layers.measured = [];
    for (const j of order) {
      const r = sc.runs[j];
      if (r.measured) {
        const m = el("g", { class: "measured-cart", "data-run": j }, gCarts);
        if (j === state.run) m.id = "measured";
        cartShape(m, "none", "measured");
        layers.measured[j] = m;
      }
      const g = el("g", { class: "cart", "data-run": j, "data-length": CART_LENGTH }, gCarts);
      if (j === state.run) g.id = "cart";
      cartShape(g, colour(j), "body");
      layers.carts[j] = g;
    }
    drawFrame();
  }

  /** Grid lines every "nice" number of metres, with their values at the edges. */
  function drawGrid(w, h) {
    const g = el("g", { id: "grid" }, plane);
    const step = niceStep(120 / state.view.s);
    const xa = (0 - state.view.ox) / state.view.s;
    const xb = (w - state.view.ox) / state.view.s;
    const ya = (state.view.oy - h) / state.view.s;
    const yb = state.view.oy / state.view.s;
    const digits = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
    for (let x = Math.ceil(xa / step) * step; x <= xb; x += step) {
      el("line", { class: "grid", x1: px(x), y1: 0, x2: px(x), y2: h }, g);
      text(fmt(x, digits), { class: "tick", x: px(x) + 3, y: h - 4 }, g);
    }
    for (let y = Math.ceil(ya / step) * step; y <= yb; y += step) {
      el("line", { class: "grid", x1: 0, y1: py(y), x2: w, y2: py(y) }, g);
      text(fmt(y, digits), { class: "tick", x: 3, y: py(y) - 3 }, g);
    }
    text(`grid ${fmt(step, digits)} m`, { class: "tick", x: w - 80, y: 14 }, g);
  }

  /** Waypoints with heading and label, stops, cusps, the goal and the starts. */
  function drawMarks(sc, ps) {
    const g = el("g", { id: "marks" }, plane);
    for (let i = 0; i < ps.length; i++) {
      const p = ps[i];
      const X = px(p.x);
      const Y = py(p.y);
      const ax = X + ARROW * Math.cos(p.theta);
      const ay = Y - ARROW * Math.sin(p.theta);
      el("line", { class: "heading", x1: X, y1: Y, x2: ax, y2: ay }, g);
      const head = 7;
      const a1 = p.theta + Math.PI - 0.45;
      const a2 = p.theta + Math.PI + 0.45;
      el("polyline", {
        class: "heading",
        points: `${ax + head * Math.cos(a1)},${ay - head * Math.sin(a1)} ${ax},${ay} ${ax + head * Math.cos(a2)},${ay - head * Math.sin(a2)}`,
      }, g);
      // A cusp: the legs into and out of p_i are driven in opposite directions.
      const dIn = sc.legs[i - 1];
      const dOut = sc.legs[i];
      const cusp = !p.goal && dIn !== undefined && dOut !== undefined && dIn * dOut < 0;
      const stop = !p.goal && p.v === 0;
      if (p.goal) {
        el("circle", { class: "goal", cx: X, cy: Y, r: 9 }, g);
        el("circle", { class: "waypoint", cx: X, cy: Y, r: 3.5 }, g);
      } else if (cusp) {
        el("polygon", { class: "cusp", points: `${X},${Y - 8} ${X + 8},${Y + 6} ${X - 8},${Y + 6}` }, g);
      } else if (stop) {
        el("rect", { class: "stop", x: X - 6, y: Y - 6, width: 12, height: 12 }, g);
      } else {
        el("circle", { class: "waypoint", cx: X, cy: Y, r: 4.5 }, g);
      }
      // The label on the side of the normal to θ_i, away from the arrow.
      const nx = -Math.sin(p.theta);
      const ny = -Math.cos(p.theta);
      let name = sc.point ? "goal" : `p${i + 1}`;
      if (p.goal && !sc.point) name += " goal";
      if (cusp) name += " cusp";
      else if (stop) name += " stop";
      text(name, { class: "label", x: X + 16 * nx - 6, y: Y + 16 * ny + 4 }, g);
    }
    for (let j = 0; j < sc.runs.length; j++) {
      const r = sc.runs[j];
      el("circle", { cx: px(r.x[0]), cy: py(r.y[0]), r: 3, fill: "#fff", stroke: colour(j), "stroke-width": 1.5 }, g);
    }
  }

  function cartTransform(q) {
    const deg = (-q.theta * 180) / Math.PI;
    return `translate(${px(q.x)} ${py(q.y)}) rotate(${deg})`;
  }

  // ---------------------------------------------------------------------------------------
  // The time plots: v(t) and ω(t)

  let plotGeom = null;

  /** The number 1, 2 or 5 × 10^e nearest to `raw` (a tick spacing). */
  function niceStep(raw) {
    const e = Math.pow(10, Math.floor(Math.log10(raw)));
    const m = raw / e;
    return (m < 1.5 ? 1 : m < 3 ? 2 : m < 7 ? 5 : 10) * e;
  }

  function drawPlots() {
    const sc = scene();
    const { w, h } = size(plots);
    plots.setAttribute("viewBox", `0 0 ${w} ${h}`);
    plots.replaceChildren();
    const left = 62;
    const right = 12;
    const gap = 26;
    const top = 8;
    const bottom = 24;
    const panelH = (h - top - bottom - gap) / 2;
    const T = duration(sc) || 1;
    const tx = (t) => left + ((w - left - right) * t) / T;
    plotGeom = { left, right, w, T, tx, panels: [] };
    const signals = [
      { key: "v", name: "v [m/s]", limit: sc.limits && sc.limits.v_max },
      { key: "omega", name: "ω [rad/s]", limit: sc.limits && sc.limits.omega_max },
    ];
    signals.forEach((sig, k) => {
      const y0 = top + k * (panelH + gap);
      let lo = Infinity;
      let hi = -Infinity;
      for (const r of sc.runs) for (const v of r[sig.key]) if (Number.isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
      if (sig.limit) { lo = Math.min(lo, -sig.limit); hi = Math.max(hi, sig.limit); }
      if (!(hi >= lo)) { lo = -1; hi = 1; }
      if (hi - lo < 1e-9) { lo -= 0.5; hi += 0.5; }
      const padv = 0.06 * (hi - lo);
      lo -= padv; hi += padv;
      const vy = (v) => y0 + (panelH * (hi - v)) / (hi - lo);
      const g = el("g", { class: "panel", id: `panel-${sig.key}` }, plots);
      el("rect", { class: "axis", x: left, y: y0, width: w - left - right, height: panelH }, g);
      const step = niceStep((hi - lo) / 5);
      const digits = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
      for (let v = Math.ceil(lo / step) * step; v <= hi; v += step) {
        el("line", { class: "grid", x1: left, y1: vy(v), x2: w - right, y2: vy(v) }, g);
        text(fmt(v, digits), { class: "tick", x: left - 6, y: vy(v) + 4, "text-anchor": "end" }, g);
      }
      // At the right, where a run that arrives is at rest and its lines are flat.
      text(sig.name, { x: w - right - 6, y: y0 + 14, "text-anchor": "end" }, g);
      if (sig.limit) {
        for (const v of [sig.limit, -sig.limit]) el("line", { class: "limit", x1: left, y1: vy(v), x2: w - right, y2: vy(v) }, g);
      }
      const r = sc.runs[state.run];
      for (const [t] of r.switches) el("line", { class: "switch", x1: tx(t), y1: y0, x2: tx(t), y2: y0 + panelH }, g);
      if (r.arrival_time !== null) el("line", { class: "arrival", x1: tx(r.arrival_time), y1: y0, x2: tx(r.arrival_time), y2: y0 + panelH }, g);
      const order = sc.runs.map((_, j) => j).filter((j) => j !== state.run).concat([state.run]);
      for (const j of order) {
        const rr = sc.runs[j];
        const pts = rr.t.map((t, i) => `${tx(t).toFixed(1)},${vy(rr[sig.key][i]).toFixed(1)}`).join(" ");
        el("polyline", { class: "signal", stroke: colour(j), "stroke-opacity": j === state.run ? 1 : 0.35, points: pts }, g);
      }
      const cursor = el("line", { class: "cursor", id: `cursor-${sig.key}`, y1: y0, y2: y0 + panelH }, g);
      plotGeom.panels.push({ cursor });
    });
    const step = niceStep(T / 8);
    const digits = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
    for (let t = 0; t <= T + 1e-9; t += step) {
      text(fmt(t, digits), { class: "tick", x: tx(t), y: h - 8, "text-anchor": "middle" }, plots);
    }
    text("t [s]", { x: left - 6, y: h - 8, "text-anchor": "end" }, plots);
    drawFrame();
  }

  // ---------------------------------------------------------------------------------------
  // One frame: carts, trails, cursors and the readout at state.t

  function drawFrame() {
    const sc = scene();
    const t = state.t;
    if (layers) {
      sc.runs.forEach((r, j) => {
        const i = sampleAt(r, t);
        const q = poseAt(r.x, r.y, r.theta, r.t, i, t);
        layers.carts[j].setAttribute("transform", cartTransform(q));
        const trail = layers.trails[j];
        trail.el.setAttribute("points", trail.pts.slice(0, i + 1).join(" ") + ` ${px(q.x).toFixed(2)},${py(q.y).toFixed(2)}`);
        if (r.measured && layers.measured[j]) {
          const m = poseAt(r.measured.x, r.measured.y, r.measured.theta, r.t, i, r.t[i]);
          layers.measured[j].setAttribute("transform", cartTransform(m));
        }
      });
    }
    if (plotGeom) {
      for (const p of plotGeom.panels) {
        const x = plotGeom.tx(t);
        p.cursor.setAttribute("x1", x);
        p.cursor.setAttribute("x2", x);
      }
    }
    readout(sc, t);
    const scrub = document.getElementById("scrubber");
    if (Number(scrub.value) !== t) scrub.value = String(t);
    document.getElementById("clock").textContent = `${fmt(t, 3)} / ${fmt(duration(sc), 3)} s`;
  }

  function readout(sc, t) {
    const r = sc.runs[state.run];
    const i = sampleAt(r, t);
    const ps = poses(sc);
    const target = ps[Math.min(r.index[i], ps.length) - 1];
    const set = (id, v) => { document.getElementById(id).textContent = v; };
    set("ro-t", `${fmt(t, 3)} s`);
    set("ro-sample", `${fmt(r.t[i], 3)} s`);
    set("ro-index", String(r.index[i]));
    set("ro-phase", r.phase[i]);
    set("ro-v", `${fmt(r.v[i], 4)} m/s`);
    set("ro-omega", `${fmt(r.omega[i], 4)} rad/s`);
    set("ro-dist", `${fmt(Math.hypot(r.x[i] - target.x, r.y[i] - target.y), 4)} m`);
    const noiseRow = document.querySelector("#readout tr.noise");
    noiseRow.hidden = !r.measured;
    if (r.measured) {
      const m = r.measured;
      set("ro-measured", `${fmt(m.x[i], 3)}, ${fmt(m.y[i], 3)}, ${fmt(m.theta[i], 3)}`);
    }
  }

  function legend(sc) {
    const box = document.getElementById("legend");
    box.replaceChildren();
    const line = (swatch, label) => {
      const d = document.createElement("div");
      const s = document.createElement("span");
      s.className = "swatch";
      s.style.background = swatch;
      d.append(s, label);
      box.append(d);
    };
    if (sc.runs.length <= 8) sc.runs.forEach((r, j) => line(colour(j), r.label));
    else line(colour(state.run), `${sc.runs.length} runs (readout: ${sc.runs[state.run].label})`);
    if (!sc.point) line("#888", "legs: arcs of the circles 𝒪, eq. (5)");
    if (sc.runs.some((r) => r.measured)) line("#d2691e", "measured pose (noise)");
    line("#999", "switch (v, ω panels)");
    if (sc.runs.some((r) => r.arrival_time !== null)) line("#c81e1e", "arrival (v, ω panels)");
    if (sc.limits) line("#be8c00", "limits ±v_max, ±ω_max");
    const d = document.createElement("div");
    d.className = "keys";
    d.textContent = "● waypoint · ■ stop · ▲ cusp · ◎ goal · ○ start · blue disc: ε";
    box.append(d);
  }

  // ---------------------------------------------------------------------------------------
  // Play, seek, controls

  function seek(t) {
    const T = duration(scene());
    state.t = Math.min(Math.max(Number(t) || 0, 0), T);
    drawFrame();
  }

  function setPlaying(on) {
    state.playing = on;
    document.getElementById("play").textContent = on ? "❚❚ pause" : "▶ play";
    if (on) {
      if (state.t >= duration(scene())) state.t = 0;
      state.lastFrame = null;
      requestAnimationFrame(tick);
    }
  }

  function tick(now) {
    if (!state.playing) return;
    if (state.lastFrame !== null) {
      const dt = ((now - state.lastFrame) / 1000) * state.speed;
      seek(state.t + dt);
      if (state.t >= duration(scene())) {
        setPlaying(false);
        return;
      }
    }
    state.lastFrame = now;
    requestAnimationFrame(tick);
  }

  /** Moves n kept samples of the readout's run forward (or back). */
  function step(n) {
    const r = scene().runs[state.run];
    let i = sampleAt(r, state.t);
    if (n < 0 && r.t[i] < state.t) i += 1;
    seek(r.t[Math.min(Math.max(i + n, 0), r.t.length - 1)]);
  }

  function setSpeed(k) {
    const sel = document.getElementById("speed");
    const i = Math.min(Math.max(sel.selectedIndex + k, 0), sel.options.length - 1);
    sel.selectedIndex = i;
    state.speed = Number(sel.value);
  }

  function loadScene(k) {
    state.scene = k;
    state.run = 0;
    state.t = 0;
    const sc = scene();
    const runSel = document.getElementById("run");
    runSel.replaceChildren(...sc.runs.map((r, j) => new Option(r.label, String(j))));
    document.getElementById("run-label").hidden = sc.runs.length < 2;
    const scrub = document.getElementById("scrubber");
    scrub.max = String(duration(sc));
    legend(sc);
    fit();
    drawPlane();
    drawPlots();
  }

  function setup() {
    const sceneSel = document.getElementById("scene");
    sceneSel.replaceChildren(...DATA.scenes.map((sc, k) => new Option(sc.title, String(k))));
    document.getElementById("scene-label").hidden = DATA.scenes.length < 2;
    sceneSel.addEventListener("change", () => {
      loadScene(Number(sceneSel.value));
      sceneSel.blur();
    });
    document.getElementById("run").addEventListener("change", (e) => {
      state.run = Number(e.target.value);
      e.target.blur();
      legend(scene());
      drawPlane();
      drawPlots();
    });
    document.getElementById("play").addEventListener("click", (e) => {
      setPlaying(!state.playing);
      e.currentTarget.blur(); // so that space is the page's key, not the button's
    });
    document.getElementById("speed").addEventListener("change", (e) => {
      state.speed = Number(e.target.value);
      e.target.blur(); // so that space and the arrows are the page's keys again
    });
    document.getElementById("scrubber").addEventListener("input", (e) => seek(e.target.value));

    plane.addEventListener("wheel", (e) => {
      e.preventDefault();
      const r = plane.getBoundingClientRect();
      zoomAt(Math.exp(-e.deltaY * 0.0015), e.clientX - r.left, e.clientY - r.top);
    }, { passive: false });
    let drag = null;
    plane.addEventListener("pointerdown", (e) => {
      drag = { x: e.clientX, y: e.clientY, ox: state.view.ox, oy: state.view.oy };
      plane.setPointerCapture(e.pointerId);
      plane.classList.add("dragging");
    });
    plane.addEventListener("pointermove", (e) => {
      if (!drag) return;
      state.view = { s: state.view.s, ox: drag.ox + e.clientX - drag.x, oy: drag.oy + e.clientY - drag.y };
      drawPlane();
    });
    const endDrag = () => { drag = null; plane.classList.remove("dragging"); };
    plane.addEventListener("pointerup", endDrag);
    plane.addEventListener("pointercancel", endDrag);
    plane.addEventListener("dblclick", () => { fit(); drawPlane(); });

    const plotSeek = (e) => {
      if (!plotGeom) return;
      const r = plots.getBoundingClientRect();
      const x = e.clientX - r.left;
      seek(((x - plotGeom.left) / (plotGeom.w - plotGeom.left - plotGeom.right)) * plotGeom.T);
    };
    plots.addEventListener("pointerdown", (e) => { plotSeek(e); plots.setPointerCapture(e.pointerId); });
    plots.addEventListener("pointermove", (e) => { if (e.buttons) plotSeek(e); });

    document.addEventListener("keydown", (e) => {
      if (e.target instanceof HTMLSelectElement) return;
      const { w, h } = size(plane);
      switch (e.key) {
        case " ": setPlaying(!state.playing); break;
        case "ArrowRight": step(e.shiftKey ? 10 : 1); break;
        case "ArrowLeft": step(e.shiftKey ? -10 : -1); break;
        case "ArrowUp": setSpeed(1); break;
        case "ArrowDown": setSpeed(-1); break;
        case "Home": seek(0); break;
        case "End": seek(duration(scene())); break;
        case "+": case "=": zoomAt(1.25, w / 2, h / 2); break;
        case "-": zoomAt(0.8, w / 2, h / 2); break;
        case "0": fit(); drawPlane(); break;
        default: return;
      }
      e.preventDefault();
    });
    window.addEventListener("resize", () => { fit(); drawPlane(); drawPlots(); });
    loadScene(0);
    document.body.setAttribute("data-ready", "true");
  }

  // For tests and the console: the state and the two actions a user takes most.
  window.sordalenView = { state, seek, play: () => setPlaying(true), pause: () => setPlaying(false), loadScene };
  setup();
})();
