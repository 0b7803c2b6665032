// The time the animation and the operating points show: the playback clock's, or — while the
// pointer hovers a time chart and nothing plays — the hovered time. Keeps the time charts'
// cursors on that time (one chart publishes to the others through uPlot's cursor sync) and
// redraws at most once per animation frame.

export class Timeline {
  constructor() {
    this.hoverTime = null;
    this.settingCursor = false;
    this.pointerInChart = false;
    this.frame = 0;
    this.playback = null;
    this.massView = null;
    this.timeCharts = [];
    this.curveCharts = [];
  }

  /** What it drives: { playback, massView, timeCharts, curveCharts }. */
  attach(parts) {
    Object.assign(this, parts);
  }

  currentTime() {
    return !this.playback.playing && this.hoverTime != null ? this.hoverTime : this.playback.t;
  }

  /** The scrubbed time wins over a hover. */
  clearHover() {
    this.hoverTime = null;
  }

  onChartPointer(inside) {
    this.pointerInChart = inside;
    if (!inside && this.hoverTime != null) {
      this.hoverTime = null;
      this.requestDraw();
    }
  }

  onChartCursor(u) {
    // uPlot also reports cursor updates after setData and our own setCursor: only a pointer
    // over a chart means the user is hovering
    if (this.settingCursor || !this.pointerInChart) return;
    const idx = u.cursor.idx;
    const t = idx == null ? null : u.data[0][idx];
    if (t === this.hoverTime) return;
    this.hoverTime = t;
    this.requestDraw();
  }

  requestDraw() {
    if (!this.frame) this.frame = requestAnimationFrame(() => { this.frame = 0; this.drawFrame(); });
  }

  drawFrame() {
    const t = this.currentTime();
    this.massView.draw(t);
    for (const c of this.curveCharts) c.redraw();
    if (this.hoverTime == null || this.playback.playing) this.setChartsCursor(t);
  }

  setChartsCursor(t) {
    const u = this.timeCharts[0]?.u;
    if (!u || !u.bbox.width) return;
    const ratio = window.devicePixelRatio || 1;
    const left = u.valToPos(t, 'x');
    if (!Number.isFinite(left)) { this.requestDraw(); return; } // scales not ready yet
    this.settingCursor = true;
    try {
      u.setCursor({ left: Math.max(0, left), top: u.bbox.height / ratio / 2 }, true, true);
    } finally {
      this.settingCursor = false;
    }
  }

  destroy() {
    cancelAnimationFrame(this.frame);
  }
}
