/* nrplanar viewer: plays a planar arm's run in the task plane, with linked time plots. Plain JavaScript and SVG,
 * no dependency and no network. Every element <div data-nrv="ID"> is mounted with the JSON of <script id="ID">.
 * The page's tests use window.nrplanarViewers (one object per mounted viewer) and the drawing transform `view`:
 * a point (x, y) [m] is drawn at SVG pixel (W/2 + scale (x - cx), H/2 - scale (y - cy)) of the task plane. */
(function () {
  "use strict";
  const SVG = "http://www.w3.org/2000/svg";
  const COLORS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
    "#bcbd22", "#17becf"];
  const SPEEDS = [0.1, 0.25, 0.5, 1, 2, 5, 10];
  const PLOT_H = 118;
  const M = { l: 50, r: 10, t: 6, b: 20 };  // plot margins [px]

  function el(tag, attrs, parent) {
    const e = document.createElementNS(SVG, tag);
    for (const k in attrs || {}) e.setAttribute(k, attrs[k]);
    if (parent) parent.appendChild(e);
    return e;
  }
  function html(tag, cls, parent, text) {
    const e = document.createElement(tag);
    if (cls) e.className = cls;
    if (text !== undefined) e.textContent = text;
    if (parent) parent.appendChild(e);
    return e;
  }
  const color = (j) => COLORS[j % COLORS.length];
  const finite = Number.isFinite;

  /* The arrays travel as one little-endian float32 buffer in base64; series[name] = [offset, rows, cols]. */
  function decode(spec) {
    const bin = atob(spec.data);
    const view = new DataView(new ArrayBuffer(bin.length));
    for (let i = 0; i < bin.length; i++) view.setUint8(i, bin.charCodeAt(i));
    const out = {};
    for (const name in spec.series) {
      const [offset, rows, cols] = spec.series[name];
      const a = new Float64Array(rows * cols);
      for (let i = 0; i < a.length; i++) a[i] = view.getFloat32(4 * (offset + i), true);
      out[name] = { rows, cols, a, at: (k, j) => a[k * cols + (j || 0)] };
    }
    return out;
  }

  /* Round tick values: steps of 1, 2 or 5 times a power of ten, about `count` of them over [lo, hi]. */
  function ticks(lo, hi, count) {
    const raw = (hi - lo) / count, p = Math.pow(10, Math.floor(Math.log10(raw))), m = raw / p;
    const step = (m < 1.5 ? 1 : m < 3 ? 2 : m < 7 ? 5 : 10) * p, values = [];
    for (let v = Math.ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step)
      values.push(Math.abs(v) < step * 1e-9 ? 0 : v);
    const digits = Math.max(0, Math.min(12, -Math.floor(Math.log10(step) + 1e-9)));
    return { values, label: (v) => v.toFixed(digits) };
  }
  /* A value for a legend or a readout; below 1e-6 of `mag` (the plot's largest magnitude) it is 0. */
  function fmt(v, mag) {
    if (!finite(v)) return "–";
    const a = Math.abs(v);
    if (mag && a < 1e-6 * mag) return "0";
    return a !== 0 && (a >= 1e5 || a < 1e-3) ? v.toExponential(2) : v.toPrecision(4).replace(/\.?0+$/, "");
  }
  /* A unit prefix that brings the largest magnitude into [1, 1000). */
  function prefix(maxAbs, unit) {
    const steps = [[1, ""], [1e3, "m"], [1e6, "µ"], [1e9, "n"], [1e12, "p"]];
    for (const [f, p] of steps) if (maxAbs * f >= 1 || f === 1e12) return { factor: f, unit: p + unit };
    return { factor: 1, unit };
  }

  /* The joint positions of configuration q: [x0, y0, x1, y1, ...], base at the origin, relative angles. */
  function joints(L, q) {
    const p = [0, 0];
    let phi = 0, x = 0, y = 0;
    for (let i = 0; i < L.length; i++) {
      phi += q[i];
      x += L[i] * Math.cos(phi);
      y += L[i] * Math.sin(phi);
      p.push(x, y);
    }
    return p;
  }

  class Viewer {
    constructor(root, spec) {
      this.root = root;
      this.spec = spec;
      this.s = decode(spec);
      this.T = this.s.t.rows;
      this.n = spec.L.length;
      this.index = 0;
      this.time = this.s.t.a[0];
      this.playing = false;
      this.speed = 1;
      this.view = null;
      this.frame = 0;
      this.sat = this.saturation();
      this.fmax = 0;  // the largest contact force, for the arrow's length
      const f = this.s.contact_force;
      if (f) for (let k = 0; k < this.T; k++) this.fmax = Math.max(this.fmax, Math.hypot(f.at(k, 0), f.at(k, 1)) || 0);
      this.build();
      this.observer = new ResizeObserver(() => this.layout());
      this.observer.observe(root);
      this.layout();
    }

    q(k) {
      const q = [], s = this.s.q;
      for (let j = 0; j < this.n; j++) q.push(s.at(k, j));
      return q;
    }
    tip(k) {
      if (this.s.x) return [this.s.x.at(k, 0), this.s.x.at(k, 1)];
      const p = joints(this.spec.L, this.q(k));
      return [p[p.length - 2], p[p.length - 1]];
    }
    /* sat[k * n + j]: joint j's applied torque differs from the commanded one at sample k */
    saturation() {
      const a = this.s.tau_applied, c = this.s.tau;
      if (!a || !c) return null;
      const sat = new Uint8Array(this.T * this.n);
      for (let i = 0; i < sat.length; i++) sat[i] = Math.abs(a.a[i] - c.a[i]) > 1e-9 * (1 + Math.abs(c.a[i])) ? 1 : 0;
      return sat;
    }

    build() {
      const spec = this.spec, root = this.root;
      root.textContent = "";
      root.classList.add("nrv");
      root.tabIndex = 0;
      const head = html("div", "nrv-head", root);
      html("span", "nrv-title", head, spec.title || "nrplanar");
      if (spec.subtitle) html("span", "nrv-sub", head, spec.subtitle);
      for (const note of spec.notes || []) html("div", "nrv-note", root, note);
      const main = html("div", "nrv-main", root);
      this.left = html("div", "nrv-left", main);
      this.plane = el("svg", { class: "nrv-plane" }, this.left);
      this.layers = {};
      for (const name of ["grid", "static", "moving"])
        this.layers[name] = el("g", { class: "nrv-" + name }, this.plane);
      this.controls();
      this.right = html("div", "nrv-right", main);
      this.plots = this.T > 1 && !spec.frames ? this.plotSpecs().map((p) => this.makePlot(p)) : [];
      if (!this.plots.length) this.right.remove();
      this.bindPlane();
      root.addEventListener("keydown", (e) => this.key(e));
    }

    controls() {
      const bar = html("div", "nrv-controls", this.left);
      const frames = this.T > 1;
      this.playButton = html("button", "nrv-play", bar, "Play");
      this.playButton.type = "button";
      this.playButton.addEventListener("click", () => (this.playing ? this.pause() : this.play()));
      this.scrub = html("input", "nrv-scrub", bar);
      Object.assign(this.scrub, { type: "range", min: 0, max: this.T - 1, step: 1, value: 0 });
      this.scrub.setAttribute("aria-label", "time");
      this.scrub.addEventListener("input", () => { this.pause(); this.setIndex(+this.scrub.value); });
      this.readout = html("span", "nrv-time", bar);
      const speed = html("select", "nrv-speed", bar);
      speed.setAttribute("aria-label", "speed");
      for (const v of SPEEDS) {
        const o = html("option", "", speed, v + "×");
        o.value = v;
        o.selected = v === 1;
      }
      speed.addEventListener("change", () => { this.speed = +speed.value; });
      this.speedSelect = speed;
      const fit = html("button", "nrv-fit", bar, "Fit");
      fit.type = "button";
      fit.title = "fit the view (or double-click the plane)";
      fit.addEventListener("click", () => this.fit());
      if (!frames) for (const e of [this.playButton, this.scrub, speed]) e.style.display = "none";
      this.status = html("div", "nrv-status", this.left);
    }

    /* The plots that the data allow: [title, unit, [series ...], extras]. */
    plotSpecs() {
      const s = this.s, lim = this.spec.limits || {}, n = this.n, out = [];
      const cols = (name, labels, opts) =>
        labels.map((label, j) => Object.assign({ name, j, label, color: color(j) }, opts));
      const joint = (sym) => Array.from({ length: n }, (_, j) => sym + (j + 1));
      const bounds = (arr, sign) => (arr || []).map((v, j) => ({ v: v === null ? NaN : sign * v, color: color(j) }))
        .filter((b) => finite(b.v));  // null: no bound on that joint
      if (s.tau && s.tau.cols) {
        const series = s.tau_applied
          ? cols("tau_applied", joint("τ"), {}).concat(cols("tau", joint("τ"), { dash: true, legend: false }))
          : cols("tau", joint("τ"), {});
        out.push({ title: s.tau_applied ? "τ applied (dashed: commanded)" : "τ", unit: "N m", series,
          bounds: bounds(lim.tau_max, 1).concat(bounds(lim.tau_max, -1)) });
      }
      if (this.sat) out.push({ title: "saturation", unit: "", series: [], rows: joint("τ") });
      out.push({ title: "q", unit: "rad", series: cols("q", joint("q"), {}),
        bounds: bounds(lim.q_min, 1).concat(bounds(lim.q_max, 1)) });
      if (s.error && s.error.a.some(finite)) out.push({ title: "task error", unit: "m", scaled: true,
        series: cols("error", ["e_x", "e_y"], {}) });
      if (s.speed) out.push({ title: "tip speed |ẋ|", unit: "m/s", series: cols("speed", ["|ẋ|"], {}) });
      if (s.contact_force)
        out.push({ title: "contact force", unit: "N", series: cols("contact_force", ["F_x", "F_y"], {}) });
      if (s.clearance) out.push({ title: "clearance", unit: "m", series: cols("clearance", ["d"], {}),
        bounds: [{ v: 0, color: "#d62728" }] });
      return out;
    }

    makePlot(p) {
      const box = html("div", "nrv-plot", this.right);
      const head = html("div", "nrv-plot-head", box);
      const title = html("b", "", head);
      p.items = p.series.filter((c) => c.legend !== false).map((c) => {
        const item = html("span", "nrv-item", head);
        item.style.color = c.color;
        return item;
      });
      p.svg = el("svg", { class: "nrv-plot-svg", height: PLOT_H }, box);
      p.frame = el("g", {}, p.svg);
      p.cursor = el("line", { class: "nrv-cursor" }, p.svg);
      const s = this.s;
      let lo = Infinity, hi = -Infinity;
      for (const c of p.series) {
        const a = s[c.name];
        for (let k = 0; k < this.T; k++) {
          const v = a.at(k, c.j);
          if (finite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
        }
      }
      for (const b of p.bounds || []) { lo = Math.min(lo, b.v); hi = Math.max(hi, b.v); }
      if (p.rows) { lo = 0; hi = p.rows.length; }
      if (!(lo <= hi)) { lo = -1; hi = 1; }
      if (hi - lo < 1e-300 || hi - lo <= 1e-12 * Math.max(Math.abs(lo), Math.abs(hi))) {
        const d = Math.abs(hi) * 0.1 || 1;
        lo -= d; hi += d;
      }
      const scale = p.scaled ? prefix(Math.max(Math.abs(lo), Math.abs(hi)), p.unit) : { factor: 1, unit: p.unit };
      p.factor = scale.factor;
      p.mag = Math.max(Math.abs(lo), Math.abs(hi)) * scale.factor;
      title.textContent = p.title + (scale.unit ? " [" + scale.unit + "]" : "");
      const pad = p.rows ? 0 : 0.06 * (hi - lo);
      p.lo = lo - pad;
      p.hi = hi + pad;
      p.svg.addEventListener("pointerdown", (e) => {
        p.svg.setPointerCapture(e.pointerId);
        this.pause();
        this.scrubPlot(p, e);
      });
      p.svg.addEventListener("pointermove", (e) => { if (p.svg.hasPointerCapture(e.pointerId)) this.scrubPlot(p, e); });
      return p;
    }

    tx(p, t) {
      const t0 = this.s.t.a[0], t1 = this.s.t.a[this.T - 1];
      return M.l + (t - t0) / (t1 - t0) * (p.w - M.l - M.r);
    }
    ty(p, v) { return M.t + (p.hi - v) / (p.hi - p.lo) * (PLOT_H - M.t - M.b); }

    drawPlot(p) {
      p.w = p.svg.clientWidth || this.right.clientWidth;
      const g = p.frame, s = this.s, T = this.T, t = s.t.a;
      g.textContent = "";
      const x0 = M.l, x1 = p.w - M.r, y0 = M.t, y1 = PLOT_H - M.b;
      el("rect", { x: x0, y: y0, width: x1 - x0, height: y1 - y0, class: "nrv-frame" }, g);
      const tt = ticks(t[0], t[T - 1], Math.max(2, Math.floor((x1 - x0) / 70)));
      for (const v of tt.values) {
        const x = this.tx(p, v);
        el("line", { x1: x, x2: x, y1: y0, y2: y1, class: "nrv-gridline" }, g);
        el("text", { x, y: y1 + 13, class: "nrv-tick", "text-anchor": "middle" }, g).textContent = tt.label(v);
      }
      if (!p.rows) {
        const yt = ticks(p.lo * p.factor, p.hi * p.factor, 4);
        for (const v of yt.values) {
          const y = this.ty(p, v / p.factor);
          el("line", { x1: x0, x2: x1, y1: y, y2: y, class: "nrv-gridline" }, g);
          el("text", { x: x0 - 4, y: y + 3.5, class: "nrv-tick", "text-anchor": "end" }, g).textContent = yt.label(v);
        }
      }
      for (const b of p.bounds || []) {
        const y = this.ty(p, b.v);
        el("line", { x1: x0, x2: x1, y1: y, y2: y, stroke: b.color, class: "nrv-bound" }, g);
      }
      for (const c of p.series) {
        const a = s[c.name];
        let d = "", pen = "M";
        for (let k = 0; k < T; k++) {
          const v = a.at(k, c.j);
          if (!finite(v)) { pen = "M"; continue; }
          d += pen + this.tx(p, t[k]).toFixed(1) + " " + this.ty(p, v).toFixed(1);
          pen = "L";
        }
        el("path", { d, stroke: c.color, class: c.dash ? "nrv-series nrv-dash" : "nrv-series" }, g);
      }
      if (p.rows) this.drawSaturation(p, g);
    }

    drawSaturation(p, g) {
      const t = this.s.t.a, n = this.n;
      for (let j = 0; j < n; j++) {
        const y = this.ty(p, n - j - 0.5);
        el("text", { x: M.l - 4, y: y + 3.5, class: "nrv-tick", "text-anchor": "end" }, g).textContent = p.rows[j];
        let d = "";
        for (let k = 0; k < this.T; k++) {
          if (!this.sat[k * n + j]) continue;
          const a = this.tx(p, t[k]), b = this.tx(p, t[Math.min(k + 1, this.T - 1)]);
          d += "M" + a.toFixed(1) + " " + y + "H" + Math.max(b, a + 1).toFixed(1);
        }
        el("path", { d, stroke: color(j), class: "nrv-satbar" }, g);
      }
    }

    scrubPlot(p, e) {
      const r = p.svg.getBoundingClientRect(), t = this.s.t.a;
      const t0 = t[0], t1 = t[this.T - 1];
      const time = t0 + (e.clientX - r.left - p.svg.clientLeft - M.l) / (p.w - M.l - M.r) * (t1 - t0);
      this.setIndex(this.indexAt(Math.min(t1, Math.max(t0, time)), true));
    }

    /* The sample at or before `time` (nearest with `nearest`). */
    indexAt(time, nearest) {
      const t = this.s.t.a;
      let lo = 0, hi = this.T - 1;
      while (lo < hi) {
        const mid = (lo + hi + 1) >> 1;
        if (t[mid] <= time) lo = mid; else hi = mid - 1;
      }
      if (nearest && lo + 1 < this.T && t[lo + 1] - time < time - t[lo]) lo++;
      return lo;
    }

    // the task plane -----------------------------------------------------------------------------------------------
    px(x, y) {
      const v = this.view;
      return [this.W / 2 + v.scale * (x - v.cx), this.H / 2 - v.scale * (y - v.cy)];
    }
    pts(list) { return list.map(([x, y]) => this.px(x, y).map((c) => c.toFixed(2)).join(",")).join(" "); }

    /* The world box of everything drawn: the arm over the run, the reference, the points and the obstacles. */
    bounds() {
      let x0 = 0, x1 = 0, y0 = 0, y1 = 0;
      const add = (x, y) => {
        if (!finite(x) || !finite(y)) return;
        x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y);
      };
      const stride = Math.max(1, Math.floor(this.T / 200));
      for (let k = 0; k < this.T; k += stride) {
        const p = joints(this.spec.L, this.q(k));
        for (let i = 0; i < p.length; i += 2) add(p[i], p[i + 1]);
      }
      const p = joints(this.spec.L, this.q(this.T - 1));
      for (let i = 0; i < p.length; i += 2) add(p[i], p[i + 1]);
      if (this.s.x_ref) for (let k = 0; k < this.T; k++) add(this.s.x_ref.at(k, 0), this.s.x_ref.at(k, 1));
      for (const [x, y] of this.spec.points || []) add(x, y);
      for (const o of this.spec.obstacles || []) {
        if (o.kind === "circle")
          for (const d of [-o.radius, o.radius]) add(o.center[0] + d, o.center[1] + d);
        for (const v of o.kind === "segment" ? [o.a, o.b] : o.kind === "polygon" ? o.vertices : []) add(v[0], v[1]);
      }
      return [x0, x1, y0, y1];
    }

    fit() {
      const [x0, x1, y0, y1] = this.bounds();
      const w = Math.max(x1 - x0, 1e-3), h = Math.max(y1 - y0, 1e-3);
      this.view = { cx: (x0 + x1) / 2, cy: (y0 + y1) / 2, scale: Math.min(this.W / (1.12 * w), this.H / (1.12 * h)) };
      this.drawStatic();
      this.drawMoving();
    }

    bindPlane() {
      const svg = this.plane;
      let drag = null;
      svg.addEventListener("pointerdown", (e) => {
        svg.setPointerCapture(e.pointerId);
        drag = { x: e.clientX, y: e.clientY, cx: this.view.cx, cy: this.view.cy };
        svg.classList.add("nrv-dragging");
      });
      svg.addEventListener("pointermove", (e) => {
        if (!drag) return;
        this.view.cx = drag.cx - (e.clientX - drag.x) / this.view.scale;
        this.view.cy = drag.cy + (e.clientY - drag.y) / this.view.scale;
        this.drawStatic();
        this.drawMoving();
      });
      const end = () => { drag = null; svg.classList.remove("nrv-dragging"); };
      svg.addEventListener("pointerup", end);
      svg.addEventListener("pointercancel", end);
      svg.addEventListener("dblclick", () => this.fit());
      svg.addEventListener("wheel", (e) => {
        e.preventDefault();
        const r = svg.getBoundingClientRect(), v = this.view;
        const mx = e.clientX - r.left - svg.clientLeft, my = e.clientY - r.top - svg.clientTop;  // inside the border
        // the world point under the mouse stays under it
        const wx = v.cx + (mx - this.W / 2) / v.scale, wy = v.cy - (my - this.H / 2) / v.scale;
        v.scale *= Math.exp(-e.deltaY * (e.deltaMode === 1 ? 0.05 : 0.0015));
        v.cx = wx - (mx - this.W / 2) / v.scale;
        v.cy = wy + (my - this.H / 2) / v.scale;
        this.drawStatic();
        this.drawMoving();
      }, { passive: false });
    }

    layout() {
      const W = Math.round(this.left.clientWidth);
      if (!W) return;  // hidden: laid out when it shows
      const H = Math.round(Math.min(560, Math.max(240, 0.82 * W)));
      const first = !this.view;
      if (!first && W === this.W && H === this.H && this.plots.every((p) => p.w === (p.svg.clientWidth || p.w))) return;
      this.W = W;
      this.H = H;
      this.plane.setAttribute("width", W);
      this.plane.setAttribute("height", H);
      for (const p of this.plots) this.drawPlot(p);
      if (first) this.fit();
      else { this.drawStatic(); this.drawMoving(); }
      this.update();
    }

    drawGrid() {
      const g = this.layers.grid, v = this.view;
      g.textContent = "";
      const [xa, ya] = [v.cx - this.W / 2 / v.scale, v.cy - this.H / 2 / v.scale];
      const [xb, yb] = [v.cx + this.W / 2 / v.scale, v.cy + this.H / 2 / v.scale];
      const count = Math.max(2, Math.floor(Math.max(this.W, this.H) / 60));
      const tk = ticks(Math.min(xa, ya), Math.max(xb, yb), count);
      for (const x of tk.values) if (x >= xa && x <= xb) {
        const [px] = this.px(x, 0);
        el("line", { x1: px, x2: px, y1: 0, y2: this.H, class: x === 0 ? "nrv-axis" : "nrv-gridline" }, g);
        if (px > 34 && px < this.W - 60)  // clear of the y labels and the corner
          el("text", { x: px + 2, y: this.H - 4, class: "nrv-tick" }, g).textContent = tk.label(x);
      }
      for (const y of tk.values) if (y >= ya && y <= yb) {
        const [, py] = this.px(0, y);
        el("line", { x1: 0, x2: this.W, y1: py, y2: py, class: y === 0 ? "nrv-axis" : "nrv-gridline" }, g);
        if (py > 14 && py < this.H - 16)
          el("text", { x: 3, y: py - 2, class: "nrv-tick" }, g).textContent = tk.label(y);
      }
      el("text", { x: this.W - 4, y: 12, class: "nrv-tick", "text-anchor": "end" }, g).textContent = "x, y [m]";
    }

    drawStatic() {
      this.drawGrid();
      const g = this.layers.static, s = this.s;
      g.textContent = "";
      const [bx, by] = this.px(0, 0);
      el("path", { d: `M${bx} ${by}l-9 14h18z`, class: "nrv-base" }, g);
      el("line", { x1: bx - 16, x2: bx + 16, y1: by + 14, y2: by + 14, class: "nrv-ground" }, g);
      for (const o of this.spec.obstacles || []) {
        if (o.kind === "circle") {
          const [cx, cy] = this.px(o.center[0], o.center[1]);
          el("circle", { cx, cy, r: o.radius * this.view.scale, class: "nrv-obstacle" }, g);
        } else if (o.kind === "segment") {
          el("polyline", { points: this.pts([o.a, o.b]), class: "nrv-obstacle nrv-wall" }, g);
        } else if (o.kind === "polygon") {
          el("polygon", { points: this.pts(o.vertices), class: "nrv-obstacle" }, g);
        }
      }
      const line = (name, cls) => {
        const a = s[name];
        if (!a) return;
        let d = "", pen = "M";
        for (let k = 0; k < this.T; k++) {
          const x = a.at(k, 0), y = a.at(k, 1);
          if (!finite(x) || !finite(y)) { pen = "M"; continue; }
          const [px, py] = this.px(x, y);
          d += pen + px.toFixed(1) + " " + py.toFixed(1);
          pen = "L";
        }
        if (d) el("path", { d, class: cls }, g);
      };
      if (this.T > 1) {
        this.tips = [];
        for (let k = 0; k < this.T; k++) this.tips.push(this.tip(k));
        el("polyline", { points: this.pts(this.tips), class: "nrv-path" }, g);
        line("x_ref", "nrv-ref");
      }
      for (const [x, y] of this.spec.points || []) {
        const [px, py] = this.px(x, y);
        el("rect", { x: px - 4, y: py - 4, width: 8, height: 8, class: "nrv-point" }, g);
      }
      this.tracePoints = this.T > 1 ? this.tips.map(([x, y]) => this.px(x, y).map((c) => c.toFixed(2)).join(",")) : [];
    }

    drawMoving() {
      const g = this.layers.moving, k = this.index, s = this.s, n = this.n;
      g.textContent = "";
      if (this.T > 1) el("polyline", { points: this.tracePoints.slice(0, k + 1).join(" "), class: "nrv-trace" }, g);
      if (s.x_ref && finite(s.x_ref.at(k, 0))) {
        const [rx, ry] = this.px(s.x_ref.at(k, 0), s.x_ref.at(k, 1));
        el("circle", { cx: rx, cy: ry, r: 5, class: "nrv-refmark" }, g);
      }
      const p = joints(this.spec.L, this.q(k)), P = [];
      for (let i = 0; i < p.length; i += 2) P.push([p[i], p[i + 1]]);
      el("polyline", { points: this.pts(P), class: "nrv-links" }, g);
      for (let i = 0; i < n; i++) {
        const [cx, cy] = this.px(P[i][0], P[i][1]);
        const saturated = this.sat && this.sat[k * n + i];
        el("circle", { cx, cy, r: 4.5, class: saturated ? "nrv-joint nrv-saturated" : "nrv-joint" }, g);
      }
      const [tx, ty] = this.px(P[n][0], P[n][1]);
      el("circle", { cx: tx, cy: ty, r: 4, class: "nrv-tip" }, g);
      const f = s.contact_force;
      if (f && this.fmax > 0) {
        const fx = f.at(k, 0), fy = f.at(k, 1), len = Math.hypot(fx, fy);
        if (len > 0) {
          const l = 50 * len / this.fmax, ux = fx / len, uy = -fy / len;
          const ex = tx + l * ux, ey = ty + l * uy;
          el("line", { x1: tx, y1: ty, x2: ex, y2: ey, class: "nrv-force" }, g);
          const head = `M${ex} ${ey}l${-8 * ux + 4 * uy} ${-8 * uy - 4 * ux}l${-8 * uy} ${8 * ux}z`;
          el("path", { d: head, class: "nrv-forcehead" }, g);
        }
      }
    }

    // time -----------------------------------------------------------------------------------------------------------
    setIndex(k) {
      k = Math.max(0, Math.min(this.T - 1, k | 0));
      this.index = k;
      if (!this.playing) this.time = this.s.t.a[k];
      this.scrub.value = k;
      if (!this.view) return;  // not laid out yet
      this.drawMoving();
      this.update();
    }

    update() {
      const k = this.index, s = this.s, t = s.t.a;
      this.readout.textContent = this.spec.frames
        ? `configuration ${k + 1} / ${this.T}`
        : `t = ${t[k].toFixed(3)} / ${t[this.T - 1].toFixed(3)} s`;
      const status = [];
      if (s.clearance) {
        const d = s.clearance.at(k);
        status.push("clearance " + fmt(d) + " m" + (d <= 0 ? " (contact)" : ""));
      }
      const f = s.contact_force;
      if (f) status.push("|F| " + fmt(Math.hypot(f.at(k, 0), f.at(k, 1))) + " N");
      if (this.sat) {
        const on = [];
        for (let j = 0; j < this.n; j++) if (this.sat[k * this.n + j]) on.push("τ" + (j + 1));
        status.push(on.length ? "saturated: " + on.join(", ") : "no saturation");
      }
      this.status.textContent = status.join("   ");
      for (const p of this.plots) {
        const x = this.tx(p, t[k]);
        for (const a of ["x1", "x2"]) p.cursor.setAttribute(a, x);
        p.cursor.setAttribute("y1", M.t);
        p.cursor.setAttribute("y2", PLOT_H - M.b);
        p.series.filter((c) => c.legend !== false).forEach((c, i) => {
          p.items[i].textContent = c.label + " " + fmt(s[c.name].at(k, c.j) * p.factor, p.mag);
        });
      }
    }

    play() {
      if (this.playing || this.T < 2) return;
      const t = this.s.t.a;
      if (this.index >= this.T - 1) this.setIndex(0);
      this.time = t[this.index];
      this.playing = true;
      this.playButton.textContent = "Pause";
      let last = null;
      const step = (now) => {
        if (!this.playing) return;
        if (last !== null) this.time += (now - last) / 1000 * this.speed;
        last = now;
        const end = this.time >= t[this.T - 1];
        this.index = end ? this.T - 1 : this.indexAt(this.time, false);
        this.scrub.value = this.index;
        this.drawMoving();
        this.update();
        if (end) this.pause(); else this.frame = requestAnimationFrame(step);
      };
      this.frame = requestAnimationFrame(step);
    }

    pause() {
      if (!this.playing) return;
      this.playing = false;
      cancelAnimationFrame(this.frame);
      this.playButton.textContent = "Play";
    }

    key(e) {
      if (e.target.tagName === "SELECT" || e.target.tagName === "INPUT" && e.key !== " ") return;
      if (e.key === " ") { e.preventDefault(); this.playing ? this.pause() : this.play(); }
      else if (e.key === "ArrowRight" || e.key === "ArrowLeft") {
        e.preventDefault();
        this.pause();
        this.setIndex(this.index + (e.key === "ArrowRight" ? 1 : -1) * (e.shiftKey ? 10 : 1));
      }
    }

    destroy() {
      this.pause();
      this.observer.disconnect();
      const i = viewers.indexOf(this);
      if (i >= 0) viewers.splice(i, 1);
      this.root.textContent = "";
    }
  }

  const viewers = window.nrplanarViewers = window.nrplanarViewers || [];

  function mount(root, spec) {
    const v = new Viewer(root, spec);
    v.setIndex(0);
    viewers.push(v);
    return v;
  }
  const data = (id) => JSON.parse(document.getElementById(id).textContent);

  /* The study page: a sortable table whose rows open their run's viewer below it. */
  function report(table) {
    const body = table.tBodies[0], heads = Array.from(table.tHead.rows[0].cells);
    const target = document.getElementById(table.dataset.viewer);
    let current = null;
    const open = (row) => {
      if (current) current.viewer.destroy();
      for (const r of body.rows) r.classList.toggle("nrv-open", r === row);
      const div = html("div", "", target);
      target.replaceChildren(div);
      current = { row, viewer: mount(div, data(row.dataset.run)) };
      if (history.replaceState) history.replaceState(null, "", "#" + row.dataset.run);
    };
    for (const row of body.rows) row.addEventListener("click", () => open(row));
    heads.forEach((th, col) => th.addEventListener("click", () => {
      const asc = th.dataset.sort !== "asc";
      for (const h of heads) delete h.dataset.sort;
      th.dataset.sort = asc ? "asc" : "desc";
      const key = (r) => {
        const c = r.cells[col], v = c.dataset.value !== undefined ? c.dataset.value : c.textContent;
        const x = parseFloat(v);
        return c.dataset.value !== undefined && v !== "" && !isNaN(x) ? x : v;
      };
      const rows = Array.from(body.rows).sort((a, b) => {
        const x = key(a), y = key(b);
        const order = typeof x === "number" && typeof y === "number" ? x - y
          : typeof x === "number" ? -1 : typeof y === "number" ? 1 : String(x).localeCompare(String(y));
        return asc ? order : -order;
      });
      body.append(...rows);
    }));
    const wanted = location.hash.slice(1);
    open(Array.from(body.rows).find((r) => r.dataset.run === wanted) || body.rows[0]);
  }

  window.nrplanarViewer = { mount, Viewer, joints };
  for (const div of document.querySelectorAll("div[data-nrv]")) mount(div, data(div.dataset.nrv));
  for (const table of document.querySelectorAll("table[data-viewer]")) report(table);
})();
