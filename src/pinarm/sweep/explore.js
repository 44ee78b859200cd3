/* pinarm's sweep.html: histograms and a scatter plot drawn by the page itself (no library, no
   network), hover for a rollout's parameters and metrics, brushing a histogram filters the table,
   clicking an embedded rollout plays it in the record_batch view (see pinarm/sweep/page.py). */
(function () {
  "use strict";
  var D = JSON.parse(document.getElementById("pinarm-sweep-data").textContent);
  var api = { ready: false };
  window.pinarmSweep = api;
  var cols = D.columns, rows = D.rows, groups = D.groups;
  var keyIndex = {};
  cols.forEach(function (c, i) { keyIndex[c.key] = i + 2; });  // row = [group, rollout, ...values]
  function value(row, key) {
    var v = row[keyIndex[key]];
    if (v === "inf") return Infinity;
    if (v === null || v === undefined) return NaN;
    return Number(v);
  }
  var embedded = {};
  D.embedded.forEach(function (e, g) { embedded[e[0] + ":" + e[1]] = g; });
  function ghostOf(row) { var g = embedded[row[0] + ":" + row[1]]; return g === undefined ? -1 : g; }
  var filters = {};  // key -> [lo, hi], hi may be Infinity (never settled)
  function passes(row) {
    for (var k in filters) {
      var v = value(row, k), f = filters[k];
      if (!(v >= f[0] && v <= f[1])) return false;
    }
    return true;
  }
  function fmt(v) {
    if (v === Infinity) return "\u221e";
    if (isNaN(v)) return "\u2014";
    var a = Math.abs(v);
    if (a !== 0 && (a >= 1e5 || a < 1e-3)) return v.toExponential(2);
    return String(Number(v.toPrecision(4)));
  }
  function describe(row) {
    var out = [groups[row[0]].name + ", rollout " + row[1]];
    cols.forEach(function (c) { out.push(c.label + ": " + fmt(value(row, c.key))); });
    return out;
  }
  var tip = document.getElementById("sweep-tip");
  function showTip(lines, x, y) {
    tip.textContent = "";
    lines.forEach(function (l) { var d = document.createElement("div"); d.textContent = l; tip.appendChild(d); });
    tip.style.display = "block";
    tip.style.left = Math.min(window.innerWidth - 300, x + 14) + "px";
    tip.style.top = (y + 14) + "px";
  }
  function hideTip() { tip.style.display = "none"; }

  // ---- the rollout table ----
  var body = document.getElementById("sweep-rows"), count = document.getElementById("sweep-count");
  var trs = rows.map(function (row) {
    var tr = document.createElement("tr");
    var cells = [groups[row[0]].name, String(row[1])].concat(cols.map(function (c) {
      var v = value(row, c.key);
      return c.key === "success" ? (v ? "yes" : "no") : fmt(v);
    }));
    cells.forEach(function (text) { var td = document.createElement("td"); td.textContent = text; tr.appendChild(td); });
    var g = ghostOf(row);
    if (g >= 0) {
      tr.className = "playable";
      tr.title = "click to play this rollout in the view below";
      tr.addEventListener("click", function () { play(g); });
    }
    body.appendChild(tr);
    return tr;
  });
  var LIMIT = 2000;  // rows drawn at once; the count says how many match
  function refresh() {
    var n = 0;
    rows.forEach(function (row, i) {
      var on = passes(row);
      trs[i].style.display = on && n < LIMIT ? "" : "none";
      if (on) n++;
    });
    var active = Object.keys(filters).map(function (k) {
      var f = filters[k], c = cols[keyIndex[k] - 2];
      return c.label + " in [" + fmt(f[0]) + ", " + fmt(f[1]) + "]";
    });
    count.textContent = n + " of " + rows.length + " rollouts match" +
      (n > LIMIT ? " (the first " + LIMIT + " are listed)" : "") +
      (active.length ? " (" + active.join("; ") + "; double-click a histogram to clear it)" : " (drag across a histogram to filter)");
    hists.forEach(function (h) { h.draw(); });
    if (scatter) scatter.draw();
  }

  // ---- the embedded view ----
  var frame = document.getElementById("sweep-view");
  function play(g) {
    if (!frame) return;
    frame.contentWindow.postMessage({ pinarm: "highlight", ghost: g }, "*");
    frame.scrollIntoView({ block: "nearest" });
    api.played = g;
  }

  // ---- canvases ----
  function canvasIn(host, h) {
    var c = document.createElement("canvas");
    c.style.width = "100%"; c.style.height = h + "px";
    host.appendChild(c);
    return c;
  }
  function prepare(c) {
    var dpr = window.devicePixelRatio || 1, w = c.clientWidth, h = c.clientHeight;
    c.width = Math.round(w * dpr); c.height = Math.round(h * dpr);
    var g = c.getContext("2d");
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.clearRect(0, 0, w, h);
    g.font = "11px sans-serif";
    return { g: g, w: w, h: h };
  }
  function ticks(lo, hi, n) {
    var span = hi - lo;
    if (!(span > 0)) return [lo];
    var step = Math.pow(10, Math.floor(Math.log10(span / n))), err = span / n / step;
    step *= err > 5 ? 10 : err > 2 ? 5 : err > 1 ? 2 : 1;
    var out = [];
    for (var v = Math.ceil(lo / step) * step; v <= hi + 1e-9 * span; v += step) out.push(Math.abs(v) < 1e-12 * span ? 0 : v);
    return out;
  }

  // ---- histograms: per metric, per controller; +inf in a bar of its own ----
  var hists = cols.filter(function (c) { return c.kind === "metric"; }).map(function (c) {
    var box = document.createElement("div");
    box.className = "hist";
    var head = document.createElement("div");
    head.className = "hist-title";
    head.textContent = c.label;
    head.title = c.about;
    box.appendChild(head);
    document.getElementById("sweep-hists").appendChild(box);
    var cv = canvasIn(box, 130);
    cv.setAttribute("data-key", c.key);
    var note = document.createElement("div");
    note.className = "hist-note";
    box.appendChild(note);
    var finite = [], inf = 0, empty = 0;
    rows.forEach(function (r) { var v = value(r, c.key); if (isFinite(v)) finite.push(v); else if (v === Infinity) inf++; else empty++; });
    var lo = Math.min.apply(null, finite.length ? finite : [0]), hi = Math.max.apply(null, finite.length ? finite : [1]);
    if (!(hi > lo)) { lo -= 0.5; hi += 0.5; }
    var nb = 24, m = { l: 34, r: inf ? 34 : 8, t: 6, b: 18 };
    var parts = [];
    if (inf) parts.push(inf + " never settled (the \u221e bar)");
    if (empty) parts.push(empty + " without a value (" + c.empty + ")");
    note.textContent = parts.join("; ");
    var h = { key: c.key, canvas: cv, lo: lo, hi: hi };
    function layout() { var w = cv.clientWidth; return { x0: m.l, x1: w - m.r, w: w }; }
    function xOf(v, L) { return v === Infinity ? L.x1 + 16 : L.x0 + (v - lo) / (hi - lo) * (L.x1 - L.x0); }
    function vOf(x, L) { return x > L.x1 + 4 ? Infinity : lo + (x - L.x0) / (L.x1 - L.x0) * (hi - lo); }
    h.draw = function () {
      var P = prepare(cv), g = P.g, L = layout();
      var counts = groups.map(function () { return { all: new Array(nb + 1).fill(0), on: new Array(nb + 1).fill(0) }; });
      rows.forEach(function (r) {
        var v = value(r, c.key);
        if (isNaN(v)) return;
        var b = v === Infinity ? nb : Math.min(nb - 1, Math.floor((v - lo) / (hi - lo) * nb));
        counts[r[0]].all[b]++;
        if (passes(r)) counts[r[0]].on[b]++;
      });
      var top = 1;
      counts.forEach(function (k) { k.all.forEach(function (n) { if (n > top) top = n; }); });
      var H = P.h - m.t - m.b, bw = (L.x1 - L.x0) / nb;
      var Y = function (n) { return m.t + H - n / top * H; };
      groups.forEach(function (grp, gi) {
        for (var b = 0; b <= nb; b++) {
          if (b === nb && !inf) continue;
          var x = b === nb ? L.x1 + 8 : L.x0 + b * bw, w = b === nb ? 18 : bw - 1;
          g.globalAlpha = 0.18; g.fillStyle = grp.color;
          g.fillRect(x, Y(counts[gi].all[b]), w, m.t + H - Y(counts[gi].all[b]));
          g.globalAlpha = 0.55;
          g.fillRect(x, Y(counts[gi].on[b]), w, m.t + H - Y(counts[gi].on[b]));
        }
      });
      g.globalAlpha = 1; g.fillStyle = "#555"; g.textAlign = "center"; g.textBaseline = "top";
      ticks(lo, hi, 5).forEach(function (v) { g.fillText(fmt(v), xOf(v, L), m.t + H + 3); });
      if (inf) g.fillText("\u221e", L.x1 + 17, m.t + H + 3);
      g.textAlign = "right"; g.textBaseline = "middle";
      g.fillText(String(top), m.l - 4, m.t + 4); g.fillText("0", m.l - 4, m.t + H);
      var f = filters[c.key];
      if (f) {
        var a = Math.max(L.x0, xOf(f[0], L)), z = f[1] === Infinity ? L.x1 + 26 : xOf(f[1], L);
        g.fillStyle = "rgba(30,30,30,0.12)"; g.fillRect(a, m.t, Math.max(2, z - a), H);
      }
    };
    var start = null;
    cv.addEventListener("pointerdown", function (e) {
      var r = cv.getBoundingClientRect(); start = e.clientX - r.left; cv.setPointerCapture(e.pointerId);
    });
    cv.addEventListener("pointermove", function (e) {
      var r = cv.getBoundingClientRect(), L = layout(), x = e.clientX - r.left;
      if (start === null) {  // the bar under the pointer: its range and its rollouts per controller
        var v = vOf(x, L), b = v === Infinity ? nb : Math.floor((v - lo) / (hi - lo) * nb);
        if (!(b >= 0 && b <= nb) || (b === nb && v !== Infinity)) { hideTip(); return; }
        var a0 = lo + b * (hi - lo) / nb, a1 = lo + (b + 1) * (hi - lo) / nb;
        var lines = [c.label + ": " + (b === nb ? "never settled (\u221e)" : fmt(a0) + " to " + fmt(a1))];
        groups.forEach(function (grp, gi) {
          var n = 0, on = 0;
          rows.forEach(function (r) {
            if (r[0] !== gi) return;
            var w = value(r, c.key);
            if (isNaN(w)) return;
            var k = w === Infinity ? nb : Math.min(nb - 1, Math.floor((w - lo) / (hi - lo) * nb));
            if (k === b) { n++; if (passes(r)) on++; }
          });
          lines.push(grp.name + ": " + n + " rollouts" + (on !== n ? " (" + on + " pass the filters)" : ""));
        });
        showTip(lines, e.clientX, e.clientY);
        return;
      }
      var a = Math.min(start, x), z = Math.max(start, x);
      if (z - a < 3) return;
      filters[c.key] = [vOf(a, L), vOf(z, L)];
      refresh();
    });
    cv.addEventListener("pointerup", function () { start = null; });
    cv.addEventListener("pointerleave", hideTip);
    cv.addEventListener("dblclick", function () { delete filters[c.key]; refresh(); });
    return h;
  });

  // ---- scatter: any column against any, controllers in color, embedded rollouts playable ----
  var scatter = null, host = document.getElementById("sweep-scatter");
  if (host && cols.length >= 2) {
    var pickX = document.getElementById("sweep-x"), pickY = document.getElementById("sweep-y");
    cols.forEach(function (c) {
      [pickX, pickY].forEach(function (sel) {
        var o = document.createElement("option"); o.value = c.key; o.textContent = c.label; sel.appendChild(o);
      });
    });
    pickX.value = D.x; pickY.value = D.y;
    var cv = canvasIn(host, 320), pts = [];
    scatter = { canvas: cv };
    scatter.draw = function () {
      var P = prepare(cv), g = P.g, kx = pickX.value, ky = pickY.value;
      var m = { l: 50, r: 12, t: 16, b: 30 };
      var xs = [], ys = [];
      rows.forEach(function (r) { var x = value(r, kx), y = value(r, ky); if (isFinite(x)) xs.push(x); if (isFinite(y)) ys.push(y); });
      var x0 = Math.min.apply(null, xs.length ? xs : [0]), x1 = Math.max.apply(null, xs.length ? xs : [1]);
      var y0 = Math.min.apply(null, ys.length ? ys : [0]), y1 = Math.max.apply(null, ys.length ? ys : [1]);
      if (!(x1 > x0)) { x0 -= 0.5; x1 += 0.5; }
      if (!(y1 > y0)) { y0 -= 0.5; y1 += 0.5; }
      var W = P.w - m.l - m.r, H = P.h - m.t - m.b;
      var X = function (v) { return v === Infinity ? m.l + W + 6 : m.l + (v - x0) / (x1 - x0) * W; };
      var Y = function (v) { return v === Infinity ? m.t - 8 : m.t + (y1 - v) / (y1 - y0) * H; };
      g.strokeStyle = "#ddd"; g.fillStyle = "#555"; g.lineWidth = 1;
      g.textAlign = "center"; g.textBaseline = "top";
      ticks(x0, x1, 6).forEach(function (v) { g.beginPath(); g.moveTo(X(v), m.t); g.lineTo(X(v), m.t + H); g.stroke(); g.fillText(fmt(v), X(v), m.t + H + 3); });
      g.textAlign = "right"; g.textBaseline = "middle";
      ticks(y0, y1, 5).forEach(function (v) { g.beginPath(); g.moveTo(m.l, Y(v)); g.lineTo(m.l + W, Y(v)); g.stroke(); g.fillText(fmt(v), m.l - 4, Y(v)); });
      if (ys.length < rows.length) { g.fillText("\u221e", m.l - 4, m.t - 8); }
      pts = [];
      rows.forEach(function (r) {
        var x = value(r, kx), y = value(r, ky);
        if (isNaN(x) || isNaN(y)) return;
        var on = passes(r), gh = ghostOf(r);
        g.globalAlpha = on ? 0.75 : 0.12;
        g.fillStyle = groups[r[0]].color;
        g.beginPath(); g.arc(X(x), Y(y), gh >= 0 ? 4.5 : 2.5, 0, 2 * Math.PI); g.fill();
        if (gh >= 0) { g.globalAlpha = 1; g.strokeStyle = "#111"; g.lineWidth = 1.5; g.stroke(); }
        pts.push({ x: X(x), y: Y(y), row: r, ghost: gh });
      });
      g.globalAlpha = 1;
      (D.fronts || []).forEach(function (f) {
        if (f.x !== kx || f.y !== ky) return;
        var line = f.rows.map(function (i) { return rows[i]; }).map(function (r) { return [X(value(r, kx)), Y(value(r, ky))]; });
        line.sort(function (a, b) { return a[0] - b[0]; });
        g.strokeStyle = groups[f.group].color; g.lineWidth = 1.5;
        g.beginPath(); line.forEach(function (p, i) { if (i === 0) g.moveTo(p[0], p[1]); else g.lineTo(p[0], p[1]); }); g.stroke();
      });
    };
    function nearest(e) {
      var r = cv.getBoundingClientRect(), x = e.clientX - r.left, y = e.clientY - r.top, best = null, d = 64;
      pts.forEach(function (p) { var q = (p.x - x) * (p.x - x) + (p.y - y) * (p.y - y); if (q < d) { d = q; best = p; } });
      return best;
    }
    cv.addEventListener("pointermove", function (e) {
      var p = nearest(e);
      if (!p) { hideTip(); return; }
      var lines = describe(p.row);
      lines.push(p.ghost >= 0 ? "click to play it below" : "not embedded (pinarm sweep --record N, or SweepResult.record([" + p.row[1] + "]))");
      showTip(lines, e.clientX, e.clientY);
    });
    cv.addEventListener("pointerleave", hideTip);
    cv.addEventListener("click", function (e) { var p = nearest(e); if (p && p.ghost >= 0) play(p.ghost); });
    pickX.addEventListener("change", scatter.draw);
    pickY.addEventListener("change", scatter.draw);
    api.points = function () { return pts.map(function (p) { return { x: p.x, y: p.y, group: p.row[0], rollout: p.row[1], ghost: p.ghost }; }); };
  }
  window.addEventListener("resize", refresh);
  api.filters = function () { return JSON.parse(JSON.stringify(filters, function (k, v) { return v === Infinity ? "inf" : v; })); };
  api.shown = function () { return rows.filter(passes).length; };
  api.clear = function () { filters = {}; refresh(); };
  refresh();
  api.ready = true;
  document.body.setAttribute("data-sweep", "ready");
})();
