// etrobo-dsl replay: the page's own script (no library, no network).
// Reads the JSON in #replay-data, draws the course and the runs in SVG, the timeline in
// SVG and the channels on canvases, and keeps them in step with one time `t`.
// The state the tests read back is window.replay.state and the #robot element's data-*.
(function () {
  "use strict";
  const D = JSON.parse(document.getElementById("replay-data").textContent);
  const SVG = "http://www.w3.org/2000/svg";
  const PALETTE = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
    "#7f7f7f", "#bcbd22", "#17becf", "#393b79", "#ad494a", "#637939", "#843c39", "#7b4173",
    "#3182bd", "#e6550d", "#31a354", "#756bb1", "#636363"];
  const EVENT_COLOURS = { fall: "#c62828", course_out: "#c62828", time_limit: "#c62828",
    watchdog: "#c62828", stuck: "#c62828", contact: "#e53935", stall: "#d81b60",
    gate: "#ef6c00", wheel: "#8e24aa", transition: "#546e7a", state: "#1e88e5",
    section: "#00897b", budget: "#6d4c41" };
  const LOUD = new Set(["fall", "course_out", "time_limit", "watchdog", "stuck", "contact", "stall"]);
  const INTERVAL_KINDS = new Set(["state", "state_exit", "section", "item_end"]);
  const SPEEDS = [0.1, 0.25, 0.5, 1, 2, 4, 10];
  const $ = (id) => document.getElementById(id);

  function f32(b64) {
    const s = atob(b64);
    const u = new Uint8Array(s.length);
    for (let i = 0; i < s.length; i++) u[i] = s.charCodeAt(i);
    return new Float32Array(u.buffer);
  }
  function el(tag, attrs, parent) {
    const e = document.createElementNS(SVG, tag);
    for (const k in attrs) e.setAttribute(k, attrs[k]);
    if (parent) parent.appendChild(e);
    return e;
  }
  function html(tag, cls, text, parent) {
    const e = document.createElement(tag);
    if (cls) e.className = cls;
    if (text !== undefined) e.textContent = text;
    if (parent) parent.appendChild(e);
    return e;
  }
  // "strategies/r_course.etr:152:5" -> "r_course.etr:152"
  function shortSource(src) {
    if (!src) return "";
    const m = /([^/\\]+?):(\d+)(?::\d+)?$/.exec(src);
    return m ? m[1] + ":" + m[2] : src.split(/[/\\]/).pop();
  }
  const fmt = (v, d) => (v === null || v === undefined || !isFinite(v)) ? "—" : Number(v).toFixed(d);

  // -- the runs ----------------------------------------------------------------------
  const labelColour = new Map();
  const runs = D.runs.map((r, i) => {
    const run = Object.assign({}, r, { index: i, t: f32(r.pose.t_s), x: f32(r.pose.x_mm),
      y: f32(r.pose.y_mm), h: f32(r.pose.heading_deg),
      ch: r.channels.map(([n, b]) => [n, f32(b)]) });
    for (const name of r.labels) if (name && !labelColour.has(name)) labelColour.set(name, PALETTE[labelColour.size % PALETTE.length]);
    run.cls = r.status.failed ? "failed" : (r.status.missed.length ? "missed" : "ok");
    run.end = Math.max(r.t_end, run.t.length ? run.t[run.t.length - 1] : 0);
    return run;
  });
  const T_MAX = Math.max(0.001, ...runs.map((r) => r.end));
  const colourOf = (name) => labelColour.get(name) || "#555";

  // index of the last sample at or before t
  function sampleAt(run, t) {
    const a = run.t;
    let lo = 0, hi = a.length - 1;
    if (hi < 0 || t <= a[0]) return 0;
    if (t >= a[hi]) return hi;
    while (hi - lo > 1) { const m = (lo + hi) >> 1; if (a[m] <= t) lo = m; else hi = m; }
    return lo;
  }
  function poseAt(run, t) {
    const n = run.t.length;
    if (!n) return { x: 0, y: 0, h: 0 };
    const i = sampleAt(run, t);
    if (i >= n - 1 || t <= run.t[0]) { const k = t <= run.t[0] ? 0 : n - 1; return { x: run.x[k], y: run.y[k], h: run.h[k] }; }
    const f = (t - run.t[i]) / (run.t[i + 1] - run.t[i] || 1);
    let dh = run.h[i + 1] - run.h[i];
    dh -= 360 * Math.round(dh / 360);
    return { x: run.x[i] + f * (run.x[i + 1] - run.x[i]), y: run.y[i] + f * (run.y[i + 1] - run.y[i]), h: run.h[i] + f * dh };
  }
  function valueAt(run, arr, t) {
    if (!arr.length) return NaN;
    const i = sampleAt(run, t);
    if (i >= arr.length - 1 || t <= run.t[0]) return arr[t <= run.t[0] ? 0 : arr.length - 1];
    const f = (t - run.t[i]) / (run.t[i + 1] - run.t[i] || 1);
    return arr[i] + f * (arr[i + 1] - arr[i]);
  }
  function labelAt(run, t) {
    let name = "";
    for (const [t0, li] of run.label_runs) { if (t0 <= t) name = run.labels[li] || ""; else break; }
    return name;
  }
  // the interval running at t; at an interval's very end (the end of the run), that one
  function intervalAt(ivs, t) {
    let found = null, ending = null;
    for (const iv of ivs) {
      if (iv[0] <= t && t < iv[1]) found = iv;
      else if (iv[0] <= t && t <= iv[1] + 1e-9) ending = iv;
    }
    return found || ending;
  }

  // -- state -------------------------------------------------------------------------
  const state = { t: 0, run: 0, playing: false, speed: 1, follow: false, x: 0, y: 0, heading: 0, label: "" };
  window.replay = { data: D, runs: runs, state: state, seek: seek, select: select, poseAt: poseAt };

  // -- the map -----------------------------------------------------------------------
  const map = $("map");
  const C = D.course;
  const bounds = (() => {
    if (C) return [-60, -60, C.mat[0] + 120, C.mat[1] + 120];
    let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    for (const r of runs) for (let i = 0; i < r.x.length; i++) {
      x0 = Math.min(x0, r.x[i]); x1 = Math.max(x1, r.x[i]); y0 = Math.min(y0, r.y[i]); y1 = Math.max(y1, r.y[i]);
    }
    if (!isFinite(x0)) { x0 = 0; y0 = 0; x1 = 1000; y1 = 1000; }
    return [x0 - 300, y0 - 300, x1 - x0 + 600, y1 - y0 + 600];
  })();
  const H = bounds[1] * 2 + bounds[3]; // flip about the middle of the bounds: y up
  let view = bounds.slice();
  function setView(v) { view = v; map.setAttribute("viewBox", v.join(" ")); }
  setView(bounds);
  const world = el("g", { transform: `matrix(1 0 0 -1 0 ${H})` }, map);
  const courseLayer = el("g", { id: "course" }, world);
  const layoutLayer = el("g", { id: "layout" }, world);
  const pathLayer = el("g", { id: "paths" }, world);
  const markLayer = el("g", { id: "marks" }, world);
  const ghostLayer = el("g", { id: "ghosts" }, world);
  const robotLayer = el("g", {}, world);
  const textLayer = el("g", { id: "labels" }, map);
  const poly = (pts) => pts.map((p) => p[0] + "," + p[1]).join(" ");

  function label(text, x, y, colour) {
    const e = el("text", { x: x, y: H - y, fill: colour, "font-size": 40 }, textLayer);
    e.textContent = text;
  }
  function drawLayout(parts) {
    layoutLayer.textContent = "";
    if (!parts) return;
    for (const b of parts.barcode) el("polygon", { points: poly(b.poly), fill: b.black ? "#000" : "#fff", stroke: "#555", "stroke-width": 1 }, layoutLayer);
    for (const o of parts.obstacles) {
      const e = el("polygon", { points: poly(o.poly), fill: "#c0392b", stroke: "#000", "stroke-width": 2 }, layoutLayer);
      el("title", {}, e).textContent = "obstacle " + o.name;
    }
  }
  function drawCourse() {
    if (!C) return;
    el("rect", { x: 0, y: 0, width: C.mat[0], height: C.mat[1], fill: "#fbfbf7", stroke: "#999", "stroke-width": 3 }, courseLayer);
    if (C.train) el("polygon", { points: poly(C.train), fill: "none", stroke: "#5d6d7e", "stroke-width": 14, "stroke-opacity": 0.45 }, courseLayer);
    for (const b of C.boards) {
      const e = el("polygon", { points: poly(b.poly), fill: "#d9c7a3", "fill-opacity": 0.8, stroke: "#8a6d3b", "stroke-width": 3 }, courseLayer);
      el("title", {}, e).textContent = "board " + b.name;
      const n = b.poly.length;
      for (const [edges, colour] of [[b.climb, "#2a9d2a"], [b.descent, "#2a6fdb"]]) for (const i of edges) {
        const p = b.poly[i], q = b.poly[(i + 1) % n];
        el("line", { x1: p[0], y1: p[1], x2: q[0], y2: q[1], stroke: colour, "stroke-width": 9 }, courseLayer);
      }
      const cx = b.poly.reduce((s, p) => s + p[0], 0) / n, cy = b.poly.reduce((s, p) => s + p[1], 0) / n;
      label(b.name, cx, cy, "#6b4f1d");
    }
    for (const p of C.parking) {
      el("polygon", { points: poly(p.poly), fill: "none", stroke: "#7b3fa0", "stroke-width": 4, "stroke-dasharray": "20 12" }, courseLayer);
      label(p.name, p.poly[0][0], p.poly[0][1], "#7b3fa0");
    }
    for (const g of C.grids) el("polygon", { points: poly(g), fill: "none", stroke: "#888", "stroke-width": 3 }, courseLayer);
    for (const l of C.lines) el("polyline", { points: poly(l), fill: "none", stroke: "#222", "stroke-width": C.line_width || 20, "stroke-linejoin": "round" }, courseLayer);
    for (const m of C.markers) el("polyline", { points: poly(m), fill: "none", stroke: "#999", "stroke-width": (C.line_width || 20) * 1.2 }, courseLayer);
    for (const s of C.sections) {
      for (const g of s.gates) el("line", { x1: g[0][0], y1: g[0][1], x2: g[1][0], y2: g[1][1], stroke: "#16a085", "stroke-width": 4, "stroke-dasharray": "10 10" }, courseLayer);
      if (s.gates.length) label(s.name, s.gates[0][0][0], s.gates[0][0][1] + 30, "#0e6655");
    }
    for (const g of C.gates) {
      const e = el("line", { x1: g.a[0], y1: g.a[1], x2: g.b[0], y2: g.b[1], stroke: g.goal ? "#c0392b" : "#e67e22", "stroke-width": 9 }, courseLayer);
      el("title", {}, e).textContent = "gate " + g.name;
      label(g.name, g.a[0], g.a[1], "#a04000");
    }
    el("circle", { cx: C.start[0], cy: C.start[1], r: 25, fill: "#27ae60" }, courseLayer);
    drawLayout({ obstacles: C.obstacles, barcode: C.barcode });
  }

  // path points `mm` apart (drawing only; the pose itself is never decimated here)
  function thin(run, i0, i1, mm) {
    const min2 = (mm || 3) * (mm || 3);
    const pts = [];
    let lx = Infinity, ly = Infinity;
    for (let i = i0; i <= i1; i++) {
      const x = run.x[i], y = run.y[i];
      if (i === i0 || i === i1 || (x - lx) * (x - lx) + (y - ly) * (y - ly) >= min2) {
        pts.push(x.toFixed(1) + "," + y.toFixed(1)); lx = x; ly = y;
      }
    }
    return pts.join(" ");
  }
  function drawPaths() {
    pathLayer.textContent = "";
    markLayer.textContent = "";
    const sel = runs[state.run];
    for (const r of runs) {  // the others first, faint; failures stand out
      if (r === sel || !r.t.length) continue;
      const attrs = r.cls === "failed" ? { stroke: "#d32f2f", "stroke-width": 7, "stroke-opacity": 0.7 }
        : r.cls === "missed" ? { stroke: "#ef6c00", "stroke-width": 5, "stroke-opacity": 0.55 }
        : { stroke: "#607d8b", "stroke-width": 4, "stroke-opacity": 0.25 };
      const e = el("polyline", Object.assign({ points: thin(r, 0, r.t.length - 1, 10), fill: "none", class: "other " + r.cls, "data-run": r.index }, attrs), pathLayer);
      el("title", {}, e).textContent = r.name + (r.status.why ? " — " + r.status.why : "");
      e.addEventListener("click", () => select(r.index));
      if (r.cls === "failed") markEnd(r);
    }
    if (!sel.t.length) return;
    // the selected run, coloured by plan item and state
    const lr = sel.label_runs.length ? sel.label_runs : [[0, 0]];
    for (let k = 0; k < lr.length; k++) {
      const i0 = sampleAt(sel, lr[k][0]);
      const i1 = k + 1 < lr.length ? Math.min(sel.t.length - 1, sampleAt(sel, lr[k + 1][0]) + 1) : sel.t.length - 1;
      if (i1 <= i0) continue;
      const name = sel.labels[lr[k][1]] || "";
      const e = el("polyline", { points: thin(sel, i0, i1), fill: "none", stroke: colourOf(name), "stroke-width": 9, "stroke-linejoin": "round", class: "selected-path" }, pathLayer);
      el("title", {}, e).textContent = name || "(no label)";
    }
    for (const ev of sel.events) {
      if (!LOUD.has(ev[1]) && ev[1] !== "gate") continue;
      const p = poseAt(sel, ev[0]);
      const m = el("circle", { cx: p.x, cy: p.y, r: LOUD.has(ev[1]) ? 28 : 16, fill: EVENT_COLOURS[ev[1]] || "#34495e", "fill-opacity": 0.8, class: "map-event" }, markLayer);
      el("title", {}, m).textContent = `${fmt(ev[0], 3)} s ${ev[1]}: ${ev[2]}`;
      m.addEventListener("click", () => seek(ev[0]));
    }
    if (sel.cls === "failed") markEnd(sel);
    drawDiffMarks();
  }
  function markEnd(r) {
    const k = r.t.length - 1;
    const x = r.x[k], y = r.y[k], s = 30;
    el("path", { d: `M${x - s},${y - s}L${x + s},${y + s}M${x - s},${y + s}L${x + s},${y - s}`, stroke: "#b71c1c", "stroke-width": 10, class: "fail-mark" }, markLayer);
  }
  function drawDiffMarks() {
    const d = D.diff;
    if (!d) return;
    for (const [key, colour] of [["apart_in_time", "#00838f"], ["apart_in_space", "#6a1b9a"]]) {
      const p = d[key];
      if (!p) continue;
      for (const side of ["a", "b"]) {
        const c = el("circle", { cx: p[side].x_mm, cy: p[side].y_mm, r: 45, fill: "none", stroke: colour, "stroke-width": 8, class: "diff-mark" }, markLayer);
        el("title", {}, c).textContent = `${key.replace(/_/g, " ")}: ${side.toUpperCase()} at ${fmt(p[side].t_s, 3)} s`;
      }
    }
  }

  const robot = el("g", { id: "robot" }, robotLayer);
  (function buildRobot() {
    const R = D.robot;
    el("rect", { x: -R.rear, y: -R.width / 2, width: R.rear + R.front, height: R.width, fill: "#1565c0", "fill-opacity": 0.35, stroke: "#0d47a1", "stroke-width": 4, rx: 12 }, robot);
    for (const s of [1, -1]) el("rect", { x: -40, y: s * R.tread / 2 - 10, width: 80, height: 20, fill: "#263238" }, robot);
    el("rect", { x: R.wheelbase - 30, y: -8, width: 60, height: 16, fill: "#263238", id: "front-wheel" }, robot);
    el("circle", { cx: R.sensor, cy: 0, r: 10, fill: "#ffeb3b", stroke: "#000", "stroke-width": 2 }, robot);
    el("path", { d: `M${R.front - 40},-30L${R.front},0L${R.front - 40},30`, fill: "none", stroke: "#0d47a1", "stroke-width": 6 }, robot);
  })();

  // -- map zoom and pan --------------------------------------------------------------
  function toWorld(evt) {
    const r = map.getBoundingClientRect();
    const s = Math.max(view[2] / r.width, view[3] / r.height);
    const ox = view[0] + (view[2] - r.width * s) / 2, oy = view[1] + (view[3] - r.height * s) / 2;
    return [ox + (evt.clientX - r.left) * s, oy + (evt.clientY - r.top) * s, s];
  }
  map.addEventListener("wheel", (evt) => {
    evt.preventDefault();
    const [wx, wy] = toWorld(evt);
    const k = evt.deltaY > 0 ? 1.2 : 1 / 1.2;
    setView([wx - (wx - view[0]) * k, wy - (wy - view[1]) * k, view[2] * k, view[3] * k]);
  }, { passive: false });
  let drag = null;
  map.addEventListener("mousedown", (evt) => { drag = { x: evt.clientX, y: evt.clientY, v: view.slice(), s: toWorld(evt)[2] }; });
  window.addEventListener("mousemove", (evt) => {
    if (!drag) return;
    setView([drag.v[0] - (evt.clientX - drag.x) * drag.s, drag.v[1] - (evt.clientY - drag.y) * drag.s, drag.v[2], drag.v[3]]);
  });
  window.addEventListener("mouseup", () => { drag = null; });
  map.addEventListener("dblclick", () => setView(bounds));

  // -- the runs list, the diff and the events ------------------------------------------
  function buildRuns() {
    const box = $("runs");
    box.textContent = "";
    const nFail = runs.filter((r) => r.cls === "failed").length, nMiss = runs.filter((r) => r.cls === "missed").length;
    html("div", "run", `${runs.length} run${runs.length > 1 ? "s" : ""}: ${nFail} failed, ${nMiss} missed a section`, box).style.cursor = "default";
    for (const r of runs) {
      const row = html("div", "run " + r.cls + (r.index === state.run ? " selected" : ""), undefined, box);
      row.dataset.run = r.index;
      html("span", "mark", r.cls === "failed" ? "✖" : r.cls === "missed" ? "◐" : "✔", row);
      html("span", "", r.name, row);
      const rt = r.status.result_time_s;
      html("span", "", rt === null || rt === undefined ? fmt(r.end, 2) + " s" : "result " + fmt(rt, 2) + " s", row);
      const why = r.status.why || (r.status.missed.length ? "missed " + r.status.missed.join(", ") : "");
      html("span", "why", why, row).title = why;
      row.addEventListener("click", () => select(r.index));
    }
  }
  function buildDiff() {
    const d = D.diff, box = $("diff");
    if (!d) return;
    html("b", "", `diff: A ${d.a.name} · B ${d.b.name}`, box);
    const ia = runs.findIndex((r) => r.name === d.a.name);
    const jump = (text, t, run) => {
      const s = html("span", "jump", text);
      s.addEventListener("click", () => { if (run >= 0) select(run); seek(t); });
      return s;
    };
    for (const [key, what] of [["apart_in_time", "apart in time"], ["apart_in_space", "paths part"]]) {
      const p = d[key], line = html("div", "", undefined, box);
      if (!p) { line.textContent = `${what}: never more than ${d.threshold_mm} mm apart`; continue; }
      line.append(`${what} (${fmt(p.distance_mm, 0)} mm) at `, jump(`${fmt(p.a.t_s, 3)} s`, p.a.t_s, ia),
        `, s = ${fmt(p.a.s_mm, 0)} mm, A in ${p.a.state || p.a.item || "—"}, B in ${p.b.state || p.b.item || "—"}`);
    }
    const fd = d.events.first_different, line = html("div", "", undefined, box);
    if (!fd) line.textContent = "events: the same sequence";
    else {
      const e = fd.a || fd.b;
      line.append("first different event: ", jump(`#${fd.index} at ${fmt(e.t_s, 3)} s`, e.t_s, fd.a ? ia : -1),
        ` A: ${fd.a ? fd.a.kind + " " + fd.a.text.slice(0, 60) : "(none)"} · B: ${fd.b ? fd.b.kind + " " + fd.b.text.slice(0, 60) : "(none)"}`);
    }
    for (const [key, head] of [["items", "plan item"], ["states", "state"]]) {
      const rows = d.durations[key];
      if (!rows.length) continue;
      const tab = html("table", "", undefined, box);
      const hr = html("tr", "", undefined, tab);
      for (const h of [head, "A s", "B s", "B−A"]) html("th", "", h, hr);
      for (const r of rows) {
        const tr = html("tr", "", undefined, tab);
        html("td", "", r.name, tr); html("td", "", fmt(r.a_s, 3), tr); html("td", "", fmt(r.b_s, 3), tr);
        const dd = html("td", "", r.delta_s === null ? "—" : (r.delta_s > 0 ? "+" : "") + fmt(r.delta_s, 3), tr);
        if (r.delta_s !== null && Math.abs(r.delta_s) >= 0.1) dd.style.fontWeight = "600";
      }
    }
  }
  let eventRows = [], nowRow = null;
  function buildEvents() {
    const box = $("events"), q = $("event-filter").value.trim().toLowerCase();
    box.textContent = "";
    eventRows = [];
    nowRow = null;
    runs[state.run].events.forEach((ev, i) => {
      if (q && !(ev[1] + " " + ev[2]).toLowerCase().includes(q)) return;
      const row = html("div", "ev", undefined, box);
      row.dataset.t = ev[0];
      row.dataset.index = i;
      html("span", "", fmt(ev[0], 3), row);
      html("span", "k", ev[1], row).style.color = EVENT_COLOURS[ev[1]] || "#37474f";
      const x = html("span", "x", ev[2] + (ev[3] ? "  " : ""), row);
      if (ev[3]) html("span", "src", shortSource(ev[3]), x);
      row.title = `${ev[1]}: ${ev[2]}${ev[3] ? "\n" + ev[3] : ""}`;
      row.addEventListener("click", () => seek(ev[0]));
      eventRows.push([ev[0], row]);
    });
  }
  $("event-filter").addEventListener("input", buildEvents);

  // -- the timeline --------------------------------------------------------------------
  const tl = $("timeline");
  const TL_LEFT = 150, ROW = 14;
  let tlCursor = null, tlWidth = 800;
  const tx = (t) => TL_LEFT + (t / T_MAX) * (tlWidth - TL_LEFT - 10);
  function buildTimeline() {
    tl.textContent = "";
    tlWidth = Math.max(400, tl.clientWidth || tl.parentNode.clientWidth || 800);
    const run = runs[state.run];
    const rows = [["plan", run.timelines.plan, true]];
    for (const [m, ivs] of run.timelines.machines) rows.push([m, ivs, true]);
    const kinds = [];
    for (const ev of run.events) if (!INTERVAL_KINDS.has(ev[1]) && !kinds.includes(ev[1])) kinds.push(ev[1]);
    kinds.sort((a, b) => (LOUD.has(b) - LOUD.has(a)) || (a < b ? -1 : a > b ? 1 : 0));
    for (const k of kinds) rows.push([k, run.events.filter((e) => e[1] === k), false]);
    const height = 18 + rows.length * ROW + 4;
    tl.setAttribute("height", height);
    tl.setAttribute("viewBox", `0 0 ${tlWidth} ${height}`);
    const bg = el("rect", { x: TL_LEFT, y: 0, width: tlWidth - TL_LEFT, height: height, fill: "#fafafa" }, tl);
    bg.addEventListener("click", (evt) => {
      const r = tl.getBoundingClientRect();
      seek(((evt.clientX - r.left) * (tlWidth / r.width) - TL_LEFT) / (tlWidth - TL_LEFT - 10) * T_MAX);
    });
    for (let s = 0; s <= T_MAX; s += T_MAX > 60 ? 10 : 5) {
      el("line", { x1: tx(s), x2: tx(s), y1: 12, y2: height, stroke: "#e0e0e0" }, tl);
      el("text", { x: tx(s) + 2, y: 10, fill: "#777" }, tl).textContent = s + " s";
    }
    rows.forEach(([name, items, intervals], k) => {
      const y = 16 + k * ROW;
      const lab = el("text", { x: 4, y: y + 10, fill: intervals ? "#263238" : (EVENT_COLOURS[name] || "#37474f") }, tl);
      lab.textContent = name.length > 24 ? "…" + name.slice(-23) : name;
      el("title", {}, lab).textContent = name;
      for (const it of items) {
        let m;
        if (intervals) {
          const x0 = tx(it[0]), w = Math.max(1.5, tx(it[1]) - x0);
          m = el("rect", { x: x0, y: y, width: w, height: ROW - 3, fill: colourOf(name === "plan" ? it[2] : name + "/" + it[2]), class: "iv", "data-t": it[0] }, tl);
          el("title", {}, m).textContent = `${it[2]}  ${fmt(it[0], 3)}–${fmt(it[1], 3)} s (${fmt(it[1] - it[0], 3)} s)${it[3] ? "\n" + shortSource(it[3]) : ""}`;
          if (w > 40) { const t = el("text", { x: x0 + 2, y: y + 9, fill: "#fff", "pointer-events": "none" }, tl); t.textContent = it[2].slice(0, Math.floor(w / 6)); }
        } else {
          m = el("rect", { x: tx(it[0]) - 2, y: y, width: 4, height: ROW - 3, fill: EVENT_COLOURS[name] || "#607d8b", class: "evm", "data-t": it[0], "data-kind": name }, tl);
          el("title", {}, m).textContent = `${fmt(it[0], 3)} s ${name}: ${it[2]}${it[3] ? "\n" + shortSource(it[3]) : ""}`;
        }
        const t0 = it[0];
        m.addEventListener("click", (evt) => { evt.stopPropagation(); seek(t0); });
      }
    });
    tlCursor = el("line", { x1: 0, x2: 0, y1: 12, y2: height, stroke: "#d50000", "stroke-width": 1.5, "pointer-events": "none", id: "tl-cursor" }, tl);
  }

  // -- every run's plan items, one row each (several runs) ------------------------------
  let ovCursor = null;
  function buildOverview() {
    const ov = $("overview");
    ov.textContent = "";
    if (runs.length < 2) return;
    $("overview-pane").hidden = false;
    const RH = 9, height = 4 + runs.length * RH + 2;
    ov.setAttribute("height", height);
    ov.setAttribute("viewBox", `0 0 ${tlWidth} ${height}`);
    for (const r of runs) {
      const y = 3 + r.index * RH;
      const row = el("g", { class: "ov-row " + r.cls, "data-run": r.index }, ov);
      el("rect", { x: 0, y: y - 1, width: tlWidth, height: RH, fill: r.index === state.run ? "#d7e7f5" : "transparent" }, row);
      const name = el("text", { x: 4, y: y + 7, fill: r.cls === "failed" ? "#c62828" : r.cls === "missed" ? "#ef6c00" : "#37474f",
        "font-weight": r.index === state.run ? "bold" : "normal" }, row);
      name.textContent = (r.cls === "failed" ? "✖ " : r.cls === "missed" ? "◐ " : "✔ ") + r.name;
      for (const it of r.timelines.plan) {
        const x0 = tx(it[0]);
        el("rect", { x: x0, y: y, width: Math.max(1, tx(it[1]) - x0), height: RH - 2, fill: colourOf(it[2]),
          "fill-opacity": r.cls === "ok" ? 0.45 : 0.9 }, row);
      }
      if (r.cls === "failed") el("rect", { x: tx(r.end) - 2, y: y - 1, width: 4, height: RH, fill: "#b71c1c" }, row);
      el("title", {}, row).textContent = r.name + (r.status.why ? " — " + r.status.why : "");
      row.addEventListener("click", (evt) => {
        const b = ov.getBoundingClientRect();
        const t = ((evt.clientX - b.left) * (tlWidth / b.width) - TL_LEFT) / (tlWidth - TL_LEFT - 10) * T_MAX;
        select(r.index);
        if (t > 0) seek(Math.min(t, r.end));
      });
    }
    ovCursor = el("line", { x1: 0, x2: 0, y1: 0, y2: height, stroke: "#d50000", "stroke-width": 1.5, "pointer-events": "none" }, ov);
  }

  // -- the plots -----------------------------------------------------------------------
  const PANELS = [["light", ["light_raw"]], ["motors and steering", ["left_pct", "right_pct", "steer_deg"]],
    ["speed and sonar", ["speed_mm_s", "sonar_cm"]], ["gyro", ["gyro_dps"]]];
  const NAMES = { light_raw: "light raw", left_pct: "left %", right_pct: "right %", steer_deg: "steer deg",
    speed_mm_s: "speed mm/s", sonar_cm: "sonar cm", gyro_dps: "gyro deg/s" };
  let plots = [];
  function buildPlots() {
    const box = $("plots");
    box.textContent = "";
    plots = [];
    const run = runs[state.run];
    const have = new Map(run.ch);
    const used = new Set();
    const panels = PANELS.map(([n, cols]) => [n, cols.filter((c) => have.has(c))]).filter(([, c]) => c.length);
    for (const [, cols] of panels) cols.forEach((c) => used.add(c));
    for (const [c] of run.ch) if (!used.has(c)) panels.push([c, [c]]);  // a column a newer recorder added
    for (const [name, cols] of panels) {
      const div = html("div", "plot", undefined, box);
      div.dataset.panel = name;
      const canvas = html("canvas", "", undefined, div);
      const legend = html("div", "legend", undefined, div);
      const series = cols.map((c, i) => ({ name: c, data: have.get(c), colour: PALETTE[i], span: html("span", "", "", legend) }));
      series.forEach((s) => { s.span.style.color = s.colour; });
      const plot = { div, canvas, series, base: null };
      canvas.addEventListener("click", (evt) => {
        const r = canvas.getBoundingClientRect();
        seek((evt.clientX - r.left - TL_LEFT) / (r.width - TL_LEFT - 10) * T_MAX);
      });
      plots.push(plot);
    }
    drawPlotBases();
  }
  function drawPlotBases() {
    const run = runs[state.run];
    const dpr = window.devicePixelRatio || 1;
    for (const p of plots) {
      const w = p.canvas.clientWidth || 800, h = p.canvas.clientHeight || 110;
      p.canvas.width = w * dpr; p.canvas.height = h * dpr;
      const base = document.createElement("canvas");
      base.width = p.canvas.width; base.height = p.canvas.height;
      const g = base.getContext("2d");
      g.scale(dpr, dpr);
      let lo = Infinity, hi = -Infinity;
      for (const s of p.series) for (let i = 0; i < s.data.length; i++) { const v = s.data[i]; if (isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); } }
      if (!isFinite(lo)) { lo = 0; hi = 1; }
      if (hi - lo < 1e-9) { lo -= 1; hi += 1; }
      const pad = (hi - lo) * 0.06; lo -= pad; hi += pad;
      const X = (t) => TL_LEFT + (t / T_MAX) * (w - TL_LEFT - 10), Y = (v) => 4 + (1 - (v - lo) / (hi - lo)) * (h - 16);
      p.X = X;
      g.fillStyle = "#fff"; g.fillRect(0, 0, w, h);
      g.strokeStyle = "#eee"; g.fillStyle = "#888"; g.font = "10px sans-serif";
      for (const v of [lo + pad, (lo + hi) / 2, hi - pad]) { g.beginPath(); g.moveTo(TL_LEFT, Y(v)); g.lineTo(w - 10, Y(v)); g.stroke(); g.fillText(v.toFixed(Math.abs(hi - lo) < 10 ? 1 : 0), TL_LEFT - 36, Y(v) + 3); }
      for (const ev of run.events) if (LOUD.has(ev[1]) || ev[1] === "section") {
        g.strokeStyle = EVENT_COLOURS[ev[1]] || "#ccc"; g.globalAlpha = 0.5;
        g.beginPath(); g.moveTo(X(ev[0]), 0); g.lineTo(X(ev[0]), h); g.stroke(); g.globalAlpha = 1;
      }
      // min/max per pixel column: every sample is seen, the drawing stays small
      for (const s of p.series) {
        g.strokeStyle = s.colour; g.lineWidth = 1; g.beginPath();
        let col = -1, mn = 0, mx = 0, started = false;
        const flush = () => { if (col < 0) return; if (!started) { g.moveTo(col, Y(mn)); started = true; } g.lineTo(col, Y(mn)); g.lineTo(col, Y(mx)); };
        for (let i = 0; i < s.data.length; i++) {
          const c = Math.round(X(run.t[i])), v = s.data[i];
          if (c !== col) { flush(); col = c; mn = v; mx = v; } else { mn = Math.min(mn, v); mx = Math.max(mx, v); }
        }
        flush(); g.stroke();
      }
      g.fillStyle = "#555"; g.fillText(p.div.dataset.panel, 4, 12);
      p.base = base;
    }
  }
  function drawPlotCursors() {
    const run = runs[state.run];
    const dpr = window.devicePixelRatio || 1;
    for (const p of plots) {
      const g = p.canvas.getContext("2d");
      g.setTransform(1, 0, 0, 1, 0, 0);
      g.drawImage(p.base, 0, 0);
      g.scale(dpr, dpr);
      const x = p.X(state.t);
      g.strokeStyle = "#d50000"; g.lineWidth = 1.5; g.beginPath(); g.moveTo(x, 0); g.lineTo(x, p.canvas.height); g.stroke();
      for (const s of p.series) s.span.textContent = `${NAMES[s.name] || s.name} ${fmt(valueAt(run, s.data, state.t), 1)}`;
    }
  }

  // -- keeping everything in step with t ------------------------------------------------
  function update() {
    const run = runs[state.run];
    const t = state.t;
    const p = poseAt(run, t);
    state.x = p.x; state.y = p.y; state.heading = p.h;
    state.label = labelAt(run, t);
    const drawable = run.t.length > 0 && isFinite(p.x) && isFinite(p.y) && isFinite(p.h);
    robot.style.display = drawable ? "" : "none";  // an empty or damaged trace: no robot
    if (drawable) robot.setAttribute("transform", `translate(${p.x.toFixed(2)} ${p.y.toFixed(2)}) rotate(${p.h.toFixed(3)})`);
    robot.dataset.x = p.x.toFixed(2); robot.dataset.y = p.y.toFixed(2); robot.dataset.heading = p.h.toFixed(3);
    robot.dataset.t = t.toFixed(4); robot.dataset.run = run.index;
    const sc = run.ch.find((c) => c[0] === "steer_deg");
    if (sc && isFinite(valueAt(run, sc[1], t))) $("front-wheel").setAttribute("transform", `rotate(${(-valueAt(run, sc[1], t)).toFixed(1)} ${D.robot.wheelbase} 0)`);
    ghostLayer.textContent = "";
    for (const r of runs) {
      if (r === run || !r.t.length) continue;
      const q = poseAt(r, Math.min(t, r.end));
      if (!isFinite(q.x) || !isFinite(q.y)) continue;
      el("circle", { cx: q.x, cy: q.y, r: 22, fill: r.cls === "failed" ? "#d32f2f" : r.cls === "missed" ? "#ef6c00" : "#78909c", "fill-opacity": 0.5 }, ghostLayer);
    }
    if (state.follow) setView([p.x - view[2] / 2, H - p.y - view[3] / 2, view[2], view[3]]);
    const slider = $("slider");
    if (Math.abs(Number(slider.value) - t) > 1e-9) slider.value = t;
    const tick = Math.round(t / run.period_s);
    $("time").textContent = `${t.toFixed(3)} s · tick ${tick}`;
    const here = $("here");
    here.textContent = "";
    const item = intervalAt(run.timelines.plan, t);
    const shown = ((p.h % 360) + 540) % 360 - 180;  // traces carry the heading unwrapped
    html("span", "", `${run.name} · (${p.x.toFixed(0)}, ${p.y.toFixed(0)}) mm, ${shown.toFixed(1)}° · `, here);
    if (item) { html("b", "", item[2], here); html("span", "src", " " + shortSource(item[3]), here); }
    for (const [m, ivs] of run.timelines.machines) {
      const iv = intervalAt(ivs, t);
      if (!iv) continue;
      html("span", "", " · " + m + "/", here); html("b", "", iv[2], here); html("span", "src", " " + shortSource(iv[3]), here);
    }
    for (const c of [tlCursor, ovCursor]) if (c) { const x = tx(t); c.setAttribute("x1", x); c.setAttribute("x2", x); }
    let now = null;
    for (const [et, row] of eventRows) { if (et <= t + 1e-9) now = row; else break; }
    if (now !== nowRow) {
      if (nowRow) nowRow.classList.remove("now");
      if (now) {
        now.classList.add("now");
        const box = $("events"), top = now.offsetTop - box.offsetTop;  // scroll the list, not the page
        if (top < box.scrollTop || top > box.scrollTop + box.clientHeight - 20) box.scrollTop = top - box.clientHeight / 2;
      }
      nowRow = now;
    }
    drawPlotCursors();
  }
  function seek(t) {
    state.t = Math.min(T_MAX, Math.max(0, Number(t) || 0));
    update();
  }
  function select(i) {
    state.run = Math.max(0, Math.min(runs.length - 1, i));
    const run = runs[state.run];
    document.querySelectorAll(".run[data-run]").forEach((r) => r.classList.toggle("selected", Number(r.dataset.run) === state.run));
    const st = $("run-status");
    st.className = run.cls;
    st.textContent = run.cls === "failed" ? "FAILED: " + run.status.why
      : run.cls === "missed" ? "missed: " + run.status.missed.join(", ") : "completed";
    $("slider").step = run.period_s;
    drawLayout(run.layout_parts || (C ? { obstacles: C.obstacles, barcode: C.barcode } : null));
    drawPaths(); buildEvents(); buildTimeline(); buildOverview(); buildPlots(); update();
  }

  // -- controls ------------------------------------------------------------------------
  let last = null;
  function frame(now) {
    if (!state.playing) { last = null; return; }
    if (last !== null) {
      state.t += (now - last) / 1000 * state.speed;
      if (state.t >= T_MAX) { state.t = T_MAX; setPlaying(false); }
      update();
    }
    last = now;
    if (state.playing) requestAnimationFrame(frame);
  }
  function setPlaying(on) {
    state.playing = on;
    $("play").innerHTML = on ? "&#10074;&#10074;" : "&#9654;";
    if (on) { if (state.t >= T_MAX) state.t = 0; requestAnimationFrame(frame); }
  }
  function step(dt) { setPlaying(false); seek(state.t + dt); }
  function jumpEvent(dir) {
    const evs = runs[state.run].events.map((e) => e[0]);
    const eps = 1e-6;
    const next = dir > 0 ? evs.find((t) => t > state.t + eps) : evs.filter((t) => t < state.t - eps).pop();
    if (next !== undefined) { setPlaying(false); seek(next); }
  }
  function setSpeed(k) {
    state.speed = SPEEDS[Math.max(0, Math.min(SPEEDS.length - 1, k))];
    $("speed").value = String(state.speed);
  }
  for (const s of SPEEDS) { const o = html("option", "", s + "×", $("speed")); o.value = String(s); }
  setSpeed(SPEEDS.indexOf(1));
  $("speed").addEventListener("change", (e) => { state.speed = Number(e.target.value); });
  $("play").addEventListener("click", () => setPlaying(!state.playing));
  $("back").addEventListener("click", () => step(-runs[state.run].period_s));
  $("fwd").addEventListener("click", () => step(runs[state.run].period_s));
  $("slider").max = T_MAX;
  $("slider").addEventListener("input", (e) => { setPlaying(false); seek(Number(e.target.value)); });
  $("follow").addEventListener("change", (e) => { state.follow = e.target.checked; update(); });
  $("help-button").addEventListener("click", () => { $("help").hidden = !$("help").hidden; });
  document.addEventListener("keydown", (e) => {
    if (e.target && e.target.id === "event-filter") return;
    const tick = runs[state.run].period_s;
    const keys = {
      " ": () => setPlaying(!state.playing),
      ArrowRight: () => step(e.shiftKey ? 1 : tick), ArrowLeft: () => step(e.shiftKey ? -1 : -tick),
      Home: () => step(-T_MAX), End: () => step(T_MAX),
      "]": () => jumpEvent(1), "[": () => jumpEvent(-1),
      "+": () => setSpeed(SPEEDS.indexOf(state.speed) + 1), "=": () => setSpeed(SPEEDS.indexOf(state.speed) + 1),
      "-": () => setSpeed(SPEEDS.indexOf(state.speed) - 1),
      j: () => select((state.run + 1) % runs.length), k: () => select((state.run - 1 + runs.length) % runs.length),
      f: () => { const f = runs.filter((r) => r.cls === "failed"); if (f.length) select((f.find((r) => r.index > state.run) || f[0]).index); },
      c: () => { $("follow").checked = !$("follow").checked; state.follow = $("follow").checked; update(); },
      "0": () => setView(bounds), "?": () => { $("help").hidden = !$("help").hidden; },
    };
    const fn = keys[e.key];
    if (fn && !e.ctrlKey && !e.metaKey && !e.altKey) { e.preventDefault(); fn(); }
  });
  let resizeTimer = null;
  window.addEventListener("resize", () => { clearTimeout(resizeTimer); resizeTimer = setTimeout(() => { buildTimeline(); buildOverview(); drawPlotBases(); update(); }, 150); });

  // -- start ---------------------------------------------------------------------------
  $("title").textContent = D.title + (C ? ` · course ${C.name}` : "");
  drawCourse();
  buildRuns();
  buildDiff();
  const firstFailed = runs.findIndex((r) => r.cls === "failed");
  select(runs.length > 1 && firstFailed >= 0 ? firstFailed : 0);
  document.body.dataset.ready = "1";
})();
