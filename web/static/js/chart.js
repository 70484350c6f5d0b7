// A small canvas chart of MD (left axis, with the acceptance threshold) and
// PSR (right axis) over time: the paper's MD/PSR figure, live. No chart
// library: two polylines and their axes.

const COLORS = { md: '#1f77b4', psr: '#d62728', threshold: '#1f77b4', grid: '#ddd', text: '#444' };

function niceMax(values, floor) {
  const finite = values.filter(Number.isFinite);
  const max = finite.length ? Math.max(...finite) : floor;
  return Math.max(floor, Math.ceil(max * 1.1 * 10) / 10);
}

export class MdPsrChart {
  constructor(canvas) {
    this.canvas = canvas;
    this.threshold = null;
  }

  setThreshold(tauD) { this.threshold = Number.isFinite(tauD) ? tauD : null; }

  draw(series) {
    const c = this.canvas;
    const ratio = window.devicePixelRatio || 1;
    const w = c.clientWidth, h = c.clientHeight;
    if (c.width !== Math.round(w * ratio) || c.height !== Math.round(h * ratio)) {
      c.width = Math.round(w * ratio);
      c.height = Math.round(h * ratio);
    }
    const g = c.getContext('2d');
    g.setTransform(ratio, 0, 0, ratio, 0, 0);
    g.clearRect(0, 0, w, h);
    const pad = { left: 34, right: 34, top: 8, bottom: 18 };
    const pw = w - pad.left - pad.right, ph = h - pad.top - pad.bottom;
    g.font = '10px system-ui, sans-serif';
    g.fillStyle = COLORS.text;
    if (series.length < 2 || pw <= 0 || ph <= 0) {
      g.fillText('MD / PSR appear with the first fixes', pad.left, pad.top + ph / 2);
      return;
    }
    const t0 = series[0].t, t1 = series[series.length - 1].t;
    const mdMax = niceMax(series.map((p) => p.md).concat(this.threshold ?? []), 1.0);
    const psrMax = niceMax(series.map((p) => p.psr), 5.0);
    const x = (t) => pad.left + ((t - t0) / Math.max(t1 - t0, 1e-9)) * pw;
    const yMd = (v) => pad.top + ph - (v / mdMax) * ph;
    const yPsr = (v) => pad.top + ph - (v / psrMax) * ph;

    g.strokeStyle = COLORS.grid;
    g.lineWidth = 1;
    g.strokeRect(pad.left, pad.top, pw, ph);
    g.fillStyle = COLORS.md;
    g.fillText('MD', 4, pad.top + 8);
    g.fillText(mdMax.toFixed(1), 4, pad.top + 20);
    g.fillText('0', 4, pad.top + ph);
    g.fillStyle = COLORS.psr;
    g.fillText('PSR', w - pad.right + 4, pad.top + 8);
    g.fillText(psrMax.toFixed(0), w - pad.right + 4, pad.top + 20);
    g.fillStyle = COLORS.text;
    g.fillText(`last ${Math.round(t1 - t0)} s`, pad.left, h - 4);

    if (this.threshold !== null) {
      g.strokeStyle = COLORS.threshold;
      g.setLineDash([4, 3]);
      g.beginPath();
      g.moveTo(pad.left, yMd(this.threshold));
      g.lineTo(pad.left + pw, yMd(this.threshold));
      g.stroke();
      g.setLineDash([]);
    }
    const line = (key, y, color) => {
      g.strokeStyle = color;
      g.lineWidth = 1.5;
      g.beginPath();
      let drawing = false;
      for (const p of series) {
        if (!Number.isFinite(p[key])) { drawing = false; continue; }
        if (drawing) g.lineTo(x(p.t), y(p[key])); else g.moveTo(x(p.t), y(p[key]));
        drawing = true;
      }
      g.stroke();
    };
    line('md', yMd, COLORS.md);
    line('psr', yPsr, COLORS.psr);
  }
}
