/* pinarm's batch pages (pinarm/viz/batch.py): the ghosts and the rollout list. Put by
   pinarm/viz/html.py inside player.js's closure, where %%GHOSTS%% stands. */
// ---- a batch page's ghosts: one table of poses moves every one (batch.py) ----
  function makeGhosts(viewer, g) {
    var width = g.nodes.length * 7, poses = g.poses;
    var objects = g.nodes.map(function (p) { return viewer.scene_tree.find(p).object; });
    var roots = g.roots.map(function (p) { return viewer.scene_tree.find(p).object; });
    var only = g.only.map(function (list) {
      return list.map(function (p) { return viewer.scene_tree.find(p).object; });
    });
    var me = { count: roots.length, current: -1 };
    me.show = function (k) {
      var base = k * width;
      for (var n = 0; n < objects.length; n++) {
        var o = objects[n], i = base + 7 * n;
        o.position.set(poses[i], poses[i + 1], poses[i + 2]);
        o.quaternion.set(poses[i + 3], poses[i + 4], poses[i + 5], poses[i + 6]);
      }
    };
    me.highlight = function (h) {
      me.current = h;
      roots.forEach(function (root, r) {
        var on = r === h;
        root.traverse(function (o) {
          if (!o.material) return;
          [].concat(o.material).forEach(function (m) {
            if (m.userData.pinarmOpacity === undefined) m.userData.pinarmOpacity = m.opacity;
            m.transparent = !on || m.userData.pinarmOpacity < 1;
            m.opacity = on ? m.userData.pinarmOpacity : g.opacity * m.userData.pinarmOpacity;
            m.depthWrite = on;
            m.needsUpdate = true;
          });
          o.renderOrder = on ? 1 : 0;
        });
        only[r].forEach(function (o) { if (o) o.visible = on; });
      });
    };
    return me;
  }
  function makeList(table, pick) {
    var host = document.getElementById("pinarm-panel");
    var box = document.createElement("div");
    box.id = "pinarm-rollouts";
    var t = document.createElement("table"), head = document.createElement("tr");
    table.columns.forEach(function (c) {
      var th = document.createElement("th"); th.textContent = c; head.appendChild(th);
    });
    t.appendChild(head);
    var trs = table.rows.map(function (row, g) {
      var tr = document.createElement("tr");
      tr.setAttribute("data-ghost", String(g));
      row.forEach(function (v) { var td = document.createElement("td"); td.textContent = v; tr.appendChild(td); });
      tr.addEventListener("click", function () { pick(g); });
      t.appendChild(tr);
      return tr;
    });
    box.appendChild(t);
    host.appendChild(box);
    return { mark: function (g) {
      trs.forEach(function (tr, i) { tr.classList.toggle("on", i === g); });
      if (trs[g] && trs[g].scrollIntoView) trs[g].scrollIntoView({ block: "nearest" });
    } };
  }

