"""The caption drawn over the 3-D view: the run's name, the time and a legend.

meshcat has no text overlay of its own, so the page gets a small HTML box (:func:`hud_html`),
added to meshcat's self-contained export and to the page the live viewer serves. The box reads
what to show from the scene itself, so the export and the live page need nothing else:

* ``/hud``'s ``userdata`` property: ``{"name", "t0", "t", "live", "legend"}`` (the run's name,
  its first sample time [s], the time of the still shown [s], whether the time follows the live
  clock, and ``[label, "#rrggbb", "line" | "solid"]`` entries);
* ``/hud/clock``'s position x: the time [s] of the pose shown, set at each frame of a live view
  or a replay (a transform replaces the last, so the server keeps one, however long the run);
* while meshcat's animation plays, the time is ``t0`` plus the animation's own clock.

No meshcat import here: the viewer's server process serves the page with it.
"""

from __future__ import annotations

__all__ = ["HUD_ID", "hud_html", "inject_hud"]

HUD_ID = "impedance-lab-hud"

_HUD = """
<style>
  #%(id)s {
    position: fixed; left: 10px; top: 10px; z-index: 10; max-width: 320px;
    padding: 8px 11px; border-radius: 5px; pointer-events: none;
    background: rgba(255, 255, 255, 0.88); color: #222;
    font: 13px/1.4 system-ui, -apple-system, "Segoe UI", Helvetica, Arial, sans-serif;
  }
  #%(id)s .name { font-weight: 600; }
  #%(id)s .time { font-variant-numeric: tabular-nums; margin-bottom: 3px; }
  #%(id)s .swatch {
    display: inline-block; width: 16px; height: 4px; margin-right: 7px; vertical-align: middle;
  }
  #%(id)s .swatch.solid { height: 11px; opacity: 0.6; }
</style>
<div id="%(id)s" hidden><div class="name"></div><div class="time"></div><div class="legend"></div></div>
<script>
(function () {
  const box = document.getElementById("%(id)s");
  let shown = null;
  function node(path) {
    try { return viewer.scene_tree.find(path).object; } catch (e) { return null; }
  }
  function update() {
    const hud = node(["hud"]);
    const d = hud && hud.userdata;
    if (d) {
      if (shown !== d) {
        box.querySelector(".name").textContent = d.name;
        const legend = box.querySelector(".legend");
        legend.textContent = "";
        for (const [label, colour, kind] of d.legend) {
          const row = document.createElement("div");
          const swatch = document.createElement("span");
          swatch.className = "swatch " + kind;
          swatch.style.background = colour;
          row.appendChild(swatch);
          row.appendChild(document.createTextNode(label));
          legend.appendChild(row);
        }
        box.hidden = false;
        shown = d;
      }
      let t = d.t;
      const a = viewer.animator;
      if (a && a.duration > 0 && (a.playing || a.time > 0)) {
        t = d.t0 + a.time;
      } else if (d.live) {
        const clock = node(["hud", "clock"]);
        if (clock) t = clock.position.x;
      }
      box.querySelector(".time").textContent = "t = " + t.toFixed(2) + " s";
    }
    setTimeout(update, 50);
  }
  update();
})();
</script>
"""


def hud_html() -> str:
    """The caption box and the script that fills it (HTML to put before ``</body>``)."""
    return _HUD % {"id": HUD_ID}


def inject_hud(page: str) -> str:
    """``page`` (a meshcat HTML page) with the caption box added before its ``</body>``."""
    head, sep, tail = page.rpartition("</body>")
    if not sep:
        return page + hud_html()
    return head + hud_html() + sep + tail
