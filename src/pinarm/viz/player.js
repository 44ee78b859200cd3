/* pinarm's recording page: inflate meshcat's viewer and the scene, then play it with visible
   controls and a plot panel whose cursor follows the animation (see pinarm/viz/packing.py for
   the payload, pinarm/viz/html.py for the page and its window.pinarm contract). */
(function () {
  "use strict";
  var NONCE = document.currentScript.nonce;
  var VIEWER = "%%VIEWER%%";
  var PAYLOAD = "%%PAYLOAD%%";
  var api = { ready: false, error: null };
  window.pinarm = api;

  function bytes(b64) {
    var s = atob(b64), out = new Uint8Array(s.length);
    for (var i = 0; i < s.length; i++) out[i] = s.charCodeAt(i);
    return out;
  }
  function inflate(b64) {
    var stream = new Blob([bytes(b64)]).stream().pipeThrough(new DecompressionStream("deflate"));
    return new Response(stream).arrayBuffer().then(function (b) { return new Uint8Array(b); });
  }
  function runViewer(code) {
    var s = document.createElement("script");
    s.nonce = NONCE;
    s.id = "meshcat-viewer";
    s.textContent = new TextDecoder().decode(code);
    document.head.appendChild(s);
  }

  // ---- the payload: JSON skeleton + binary buffer (packing.py) ----
  function decode(raw) {
    var n = new DataView(raw.buffer, raw.byteOffset, 4).getUint32(0, true);
    var doc = JSON.parse(new TextDecoder().decode(raw.subarray(4, 4 + n)));
    var bin = raw.subarray(4 + n);
    function unshuffle(off, count, w) {
      var out = new Uint8Array(count * w);
      for (var b = 0; b < w; b++) {
        var base = off + b * count;
        for (var i = 0; i < count; i++) out[i * w + b] = bin[base + i];
      }
      return out.buffer;
    }
    var TYPES = { Uint8Array: Uint8Array, Int32Array: Int32Array, Uint32Array: Uint32Array };
    function restore(ref) {
      var kind = ref[0], off = ref[1], count = ref[2];
      if (kind === "f32") return new Float32Array(unshuffle(off, count, 4));
      if (kind === "q16") {
        var u = new Uint16Array(unshuffle(off, count, 2)), size = ref[3], lo = ref[4], st = ref[5];
        var out = new Float32Array(count), acc = new Array(size).fill(0);
        for (var i = 0; i < count; i++) {
          var c = i % size;
          acc[c] = (acc[c] + u[i]) & 0xffff;
          out[i] = lo[c] + st[c] * acc[c];
        }
        return out;
      }
      if (kind === "u16") {
        var d = new Uint16Array(unshuffle(off, count, 2)), ints = new TYPES[ref[3]](count), a = 0;
        for (var j = 0; j < count; j++) { a = (a + d[j]) & 0xffff; ints[j] = a; }
        return ints;
      }
      if (ref[3] === "bytes") return bin.slice(off, off + count);
      var T = TYPES[ref[3]];
      return new T(bin.slice(off, off + count * T.BYTES_PER_ELEMENT).buffer);
    }
    function resolve(x) {
      if (Array.isArray(x)) return x.map(resolve);
      if (x && typeof x === "object") {
        var keys = Object.keys(x);
        if (keys.length === 1 && keys[0] === "@") return restore(x["@"]);
        var o = {};
        for (var k = 0; k < keys.length; k++) o[keys[k]] = resolve(x[keys[k]]);
        return o;
      }
      return x;
    }
    doc.commands = doc.commands.map(resolve);
    if (doc.player) doc.player = resolve(doc.player);
    return doc;
  }

  function fail(e) {
    api.error = String(e && e.stack || e);
    var box = document.getElementById("pinarm-legend");
    if (box) box.insertAdjacentText("beforeend", " — this page could not start: " + e);
    throw e;
  }

  Promise.all([inflate(VIEWER), inflate(PAYLOAD)]).then(function (parts) {
    runViewer(parts[0]);
    start(decode(parts[1]));
  }).catch(fail);

  function nextFrame() {
    return new Promise(function (r) { requestAnimationFrame(function () { requestAnimationFrame(r); }); });
  }

  function start(doc) {
    var pending = 0;
    var load = MeshCat.THREE.ImageLoader.prototype.load;
    MeshCat.THREE.ImageLoader.prototype.load = function (url, onLoad, onProgress, onError) {
      pending += 1;
      var done = function () { pending -= 1; };
      return load.call(this, url,
        function (x) { done(); if (onLoad) onLoad(x); }, onProgress,
        function (e) { done(); if (onError) onError(e); });
    };
    var pane = document.getElementById("meshcat-pane");
    var viewer = new MeshCat.Viewer(pane);
    window.viewer = viewer;
    var setSize = viewer.set_3d_pane_size;
    viewer.set_3d_pane_size = function (w, h) {  // meshcat takes the window's height
      setSize.call(this, w === undefined ? pane.clientWidth : w, h === undefined ? pane.clientHeight : h);
    };
    doc.commands.forEach(function (c) { viewer.handle_command(c); });
    viewer.set_3d_pane_size();
    if (viewer.gui.__folders["Scene"]) viewer.gui.__folders["Scene"].close();
    viewer.gui.close();
    var player = doc.player;
    if (!player) { ready(null); return; }
    var p = makePlayer(viewer, player);
    var started = Date.now();
    (function wait() {
      if (pending > 0 && Date.now() - started < 20000) { setTimeout(wait, 50); return; }
      requestAnimationFrame(function () {
        viewer.set_dirty();
        requestAnimationFrame(function () { ready(p); });
      });
    })();
  }

  function ready(p) {
    api.ready = true;
    document.body.setAttribute("data-pinarm", "ready");
    if (p && p.autoplay) p.play();
  }

  function makePlayer(viewer, cfg) {
    var c = cfg.clock, fps = c.fps, speed = c.speed, t0 = c.t0;
    var duration = (c.frames - 1) / fps;  // display seconds at the recorded speed
    var st = { tau: 0, playing: false, rate: 1, loop: false, whole: false, last: 0 };
    var $ = function (id) { return document.getElementById(id); };
    var ui = {
      play: $("pinarm-play"), slider: $("pinarm-slider"), clock: $("pinarm-clock"),
      rate: $("pinarm-rate"), loop: $("pinarm-loop"), whole: $("pinarm-whole")
    };
    viewer.animator.play();  // activates the clips; the page's clock drives them from here
    viewer.animator.pause();
    viewer.animator.folder.domElement.style.display = "none";  // meshcat's own player: not in sync
    var paths = cfg.paths.map(function (p) {
      var o = viewer.scene_tree.find(p).object;
      return o && o.geometry ? o : null;
    }).filter(Boolean);
    var panel = cfg.panel ? makePanel(cfg.panel, function (t) { seekSim(t); }, function () { pause(); }) : null;
    var ghosts = cfg.ghosts ? makeGhosts(viewer, cfg.ghosts) : null;
    var list = ghosts && cfg.table ? makeList(cfg.table, function (g) { highlight(g); }) : null;
    function highlight(g) {
      g = Math.max(0, Math.min(ghosts.count - 1, Math.floor(Number(g))));
      ghosts.highlight(g);
      if (panel) panel.highlight(g, cfg.ghosts.list[g].group);
      if (list) list.mark(g);
      viewer.set_dirty();
    }
    ui.slider.max = String(duration);
    ui.slider.step = String(1 / fps);

    function show(tau) {
      st.tau = Math.max(0, Math.min(duration, tau));
      viewer.animator.seek(st.tau);
      var k = Math.round(st.tau * fps);
      if (ghosts) ghosts.show(Math.min(k, c.frames - 1));
      paths.forEach(function (o) { o.geometry.setDrawRange(0, st.whole ? Infinity : k + 1); });
      var t = t0 + speed * st.tau;
      ui.clock.textContent = "t = " + t.toFixed(2) + " s";
      ui.slider.value = String(st.tau);
      if (panel) panel.cursor(t);
      viewer.set_dirty();
    }
    function advance(now) {  // move the clock on to the wall time `now` [ms] while playing
      var tau = st.tau + (now - st.last) / 1000 * st.rate;
      st.last = now;
      if (tau >= duration) {
        if (st.loop && duration > 0) tau = tau % duration;
        else { show(duration); setPlaying(false); return; }
      }
      show(tau);
    }
    function setPlaying(on) {
      if (st.playing && !on) { st.playing = false; advance(performance.now()); }
      if (on && st.tau >= duration - 1e-9) show(0);
      st.playing = on;
      st.last = performance.now();
      ui.play.textContent = on ? "\u275a\u275a" : "\u25b6";
      ui.play.setAttribute("aria-label", on ? "pause" : "play");
      document.body.setAttribute("data-pinarm-playing", on ? "1" : "0");
    }
    function setRate(r) {
      if (st.playing) advance(performance.now());
      st.rate = Number(r);
    }
    function play() { setPlaying(true); }
    function pause() { setPlaying(false); }
    function seekSim(t) { pause(); show((t - t0) / speed); }
    function tick(now) {
      if (st.playing) advance(Math.max(now, st.last));
      requestAnimationFrame(tick);
    }
    ui.play.addEventListener("click", function () { setPlaying(!st.playing); });
    ui.slider.addEventListener("input", function () { pause(); show(Number(ui.slider.value)); });
    ui.rate.addEventListener("change", function () { setRate(ui.rate.value); });
    ui.loop.addEventListener("change", function () { st.loop = ui.loop.checked; });
    ui.whole.addEventListener("change", function () { st.whole = ui.whole.checked; show(st.tau); });
    document.addEventListener("keydown", function (e) {
      if (e.target !== document.body && e.target.tagName !== "CANVAS") return;  // a control has it
      if (e.key === " ") { e.preventDefault(); setPlaying(!st.playing); }
      else if (e.key === "ArrowRight") { pause(); show(st.tau + 1 / fps); }
      else if (e.key === "ArrowLeft") { pause(); show(st.tau - 1 / fps); }
    });
    window.addEventListener("resize", function () { if (panel) panel.draw(); });
    if (ghosts) highlight(cfg.ghosts.highlight || 0);
    show(0);
    requestAnimationFrame(tick);

    api.t0 = t0;
    api.t1 = c.t1;
    api.fps = fps;
    api.speed = speed;
    api.frames = c.frames;
    api.duration = duration;
    api.time = function () { return t0 + speed * st.tau; };
    api.playing = function () { return st.playing; };
    api.play = play;
    api.pause = pause;
    api.seek = function (t) { seekSim(Number(t)); return nextFrame(); };
    api.setRate = function (r) { setRate(r); ui.rate.value = String(r); };
    api.setLoop = function (on) { st.loop = !!on; ui.loop.checked = st.loop; };
    api.setWholePath = function (on) { st.whole = !!on; ui.whole.checked = st.whole; show(st.tau); };
    if (ghosts) {
      api.ghosts = ghosts.count;
      api.highlight = function (g) { highlight(g); return nextFrame(); };
      api.highlighted = function () { return ghosts.current; };
      api.rollout = function (g) { return cfg.ghosts.list[g].rollout; };
      window.addEventListener("message", function (e) {  // the sweep page: play this rollout
        var m = e.data;
        if (e.source !== window.parent || !m || m.pinarm !== "highlight") return;
        highlight(m.ghost);
        show(0);
        play();
      });
    }
    api.layout = function (o) {
      var shown = { controls: "pinarm-controls", panel: "pinarm-panel", legend: "pinarm-legend" };
      Object.keys(o || {}).forEach(function (k) {
        var el = $(shown[k]);
        if (el) el.style.display = o[k] ? "" : "none";
      });
      if (o && "panel" in o) document.body.classList.toggle("no-panel", !panel || !o.panel);
      viewer.set_3d_pane_size();
      if (panel) panel.draw();
      show(st.tau);
      return nextFrame();
    };
    return { play: play, autoplay: cfg.autoplay !== false };
  }

  %%GHOSTS%%

  // ---- the plot panel: one canvas per signal, a cursor at the animation's time ----
  function makePanel(data, seek, grab) {
    var host = document.getElementById("pinarm-panel");
    var plots = data.plots.map(function (spec) {
      var box = document.createElement("div");
      box.className = "pinarm-plot";
      var head = document.createElement("div");
      head.className = "pinarm-plot-title";
      head.textContent = spec.title + (spec.unit ? " [" + spec.unit + "]" : "");
      var canvas = document.createElement("canvas");
      box.appendChild(head);
      box.appendChild(canvas);
      host.appendChild(box);
      var lo = Infinity, hi = -Infinity;
      function span(y) { for (var i = 0; i < y.length; i++) { if (y[i] < lo) lo = y[i]; if (y[i] > hi) hi = y[i]; } }
      spec.lines.forEach(function (l) { span(l.y); });
      (spec.bands || []).forEach(function (b) { span(b.lo); span(b.hi); });
      if (spec.curves) span(spec.curves);
      if (!(hi > lo)) { lo -= 1; hi += 1; }
      var pad = 0.06 * (hi - lo);
      var plot = { spec: spec, canvas: canvas, lo: lo - pad, hi: hi + pad };
      var down = false;
      function at(e) {
        var r = canvas.getBoundingClientRect(), m = plot.m;
        var f = (e.clientX - r.left - m.l) / Math.max(1, r.width - m.l - m.r);
        seek(data.t0 + Math.max(0, Math.min(1, f)) * (data.t1 - data.t0));
      }
      canvas.addEventListener("pointerdown", function (e) {
        down = true; grab(); canvas.setPointerCapture(e.pointerId); at(e);
      });
      canvas.addEventListener("pointermove", function (e) { if (down) at(e); });
      canvas.addEventListener("pointerup", function () { down = false; });
      return plot;
    });
    if (data.key && data.key.length) {
      var key = document.createElement("div");
      key.className = "pinarm-key";
      data.key.forEach(function (k) {
        var item = document.createElement("span");
        var c = document.createElement("canvas");
        c.width = 24; c.height = 8;
        var g = c.getContext("2d");
        g.strokeStyle = k.color; g.lineWidth = 2; g.setLineDash(k.dash || []);
        g.beginPath(); g.moveTo(0, 4); g.lineTo(24, 4); g.stroke();
        item.appendChild(c);
        item.appendChild(document.createTextNode(k.label));
        key.appendChild(item);
      });
      host.insertBefore(key, host.firstChild);
    }
    var now = data.t0, lit = 0, litGroup = 0;
    function drawBands(g, plot, X, Y) {
      var t = data.times[0];
      (plot.spec.bands || []).forEach(function (b) {
        if (b.group !== litGroup) return;
        g.fillStyle = b.color; g.globalAlpha = 0.18;
        g.beginPath();
        for (var i = 0; i < t.length; i++) g.lineTo(X(t[i]), Y(b.hi[i]));
        for (var k = t.length - 1; k >= 0; k--) g.lineTo(X(t[k]), Y(b.lo[k]));
        g.closePath(); g.fill();
        g.globalAlpha = 0.7; g.strokeStyle = b.color; g.lineWidth = 1; g.setLineDash([3, 3]);
        g.beginPath();
        for (var m = 0; m < t.length; m++) { if (m === 0) g.moveTo(X(t[m]), Y(b.mid[m])); else g.lineTo(X(t[m]), Y(b.mid[m])); }
        g.stroke();
        g.globalAlpha = 1; g.setLineDash([]);
      });
      if (!plot.spec.curves) return;
      var nv = plot.spec.nv, width = data.ghosts * nv, y = plot.spec.curves, tc = data.times[1];
      var until = data.until ? data.until[lit] : Infinity;
      for (var j = 0; j < nv; j++) {
        g.strokeStyle = data.key[j] ? data.key[j].color : "#222"; g.lineWidth = 1.6;
        g.beginPath();
        for (var i2 = 0; i2 < tc.length && tc[i2] <= until + 1e-9; i2++) {
          var v = y[i2 * width + lit * nv + j];
          if (i2 === 0) g.moveTo(X(tc[i2]), Y(v)); else g.lineTo(X(tc[i2]), Y(v));
        }
        g.stroke();
      }
    }
    function drawOne(plot) {
      var cv = plot.canvas, dpr = window.devicePixelRatio || 1;
      var w = cv.clientWidth, h = cv.clientHeight;
      if (w === 0 || h === 0) return;
      if (cv.width !== Math.round(w * dpr) || cv.height !== Math.round(h * dpr)) {
        cv.width = Math.round(w * dpr); cv.height = Math.round(h * dpr);
      }
      var g = cv.getContext("2d");
      g.setTransform(dpr, 0, 0, dpr, 0, 0);
      g.clearRect(0, 0, w, h);
      var m = plot.m = { l: 44, r: 8, t: 4, b: 16 };
      var X = function (t) { return m.l + (t - data.t0) / (data.t1 - data.t0 || 1) * (w - m.l - m.r); };
      var Y = function (v) { return m.t + (plot.hi - v) / (plot.hi - plot.lo) * (h - m.t - m.b); };
      g.font = "10px sans-serif";
      g.fillStyle = "#555";
      g.strokeStyle = "#ddd";
      g.lineWidth = 1;
      g.setLineDash([]);
      ticks(plot.lo, plot.hi, Math.max(2, Math.min(6, Math.floor((h - m.t - m.b) / 22)))).forEach(function (v) {
        g.beginPath(); g.moveTo(m.l, Y(v)); g.lineTo(w - m.r, Y(v)); g.stroke();
        g.textAlign = "right"; g.textBaseline = "middle";
        g.fillText(fmt(v), m.l - 4, Y(v));
      });
      ticks(data.t0, data.t1, Math.max(2, Math.min(10, Math.floor((w - m.l - m.r) / 40)))).forEach(function (t) {
        g.textAlign = "center"; g.textBaseline = "top";
        g.fillText(fmt(t), X(t), h - m.b + 3);
      });
      if (plot.lo < 0 && plot.hi > 0) {
        g.strokeStyle = "#999"; g.beginPath(); g.moveTo(m.l, Y(0)); g.lineTo(w - m.r, Y(0)); g.stroke();
      }
      g.save();
      g.beginPath(); g.rect(m.l, m.t, w - m.l - m.r, h - m.t - m.b); g.clip();
      drawBands(g, plot, X, Y);
      plot.spec.lines.forEach(function (l) {
        var t = data.times[l.run];
        g.strokeStyle = l.color; g.lineWidth = 1.3; g.setLineDash(l.dash || []);
        g.beginPath();
        for (var i = 0; i < l.y.length; i++) {
          if (i === 0) g.moveTo(X(t[i]), Y(l.y[i])); else g.lineTo(X(t[i]), Y(l.y[i]));
        }
        g.stroke();
      });
      g.restore();
      g.setLineDash([]);
      g.strokeStyle = "#222"; g.lineWidth = 1.5;
      g.beginPath(); g.moveTo(X(now), m.t); g.lineTo(X(now), h - m.b); g.stroke();
    }
    function draw() { plots.forEach(drawOne); }
    draw();
    return {
      cursor: function (t) { now = t; draw(); }, draw: draw,
      highlight: function (g, group) { lit = g; litGroup = group; draw(); }
    };
  }
  function ticks(lo, hi, n) {
    var span = hi - lo;
    if (!(span > 0)) return [lo];
    var step = Math.pow(10, Math.floor(Math.log10(span / n)));
    var err = span / n / step;
    step *= err > 5 ? 10 : err > 2 ? 5 : err > 1 ? 2 : 1;  // the smallest round step ≥ span / n
    var out = [];
    for (var v = Math.ceil(lo / step) * step; v <= hi + 1e-9 * span; v += step) out.push(Math.abs(v) < 1e-12 * span ? 0 : v);
    return out;
  }
  function fmt(v) {
    var a = Math.abs(v);
    if (a === 0) return "0";
    if (a >= 1000 || a < 0.01) return v.toExponential(0);
    return String(Number(v.toPrecision(3)));
  }
})();
