// The top view (2D canvas): the paper's Fig. 3b-c live. World-fixed, x up and y to the left
// (seen from above), centred on the support polygon (smoothed, so support changes do not jump).

import { COLORS, circlePoints } from './scene.js';

const css = ([r, g, b, a = 1], alpha = a) => `rgba(${Math.round(r * 255)},${Math.round(g * 255)},${Math.round(b * 255)},${alpha})`;

const LEGEND = [
  ['soles', COLORS.sole, 'rect'],
  ['support polygon', COLORS.support, 'line'],
  ['safe circle', COLORS.safe, 'line'],
  ['planned steps', COLORS.planned, 'rect'],
  ['head', COLORS.head, 'dot'],
  ['CoM', COLORS.com, 'dot'],
  ['ZMP', COLORS.zmp, 'dot'],
  ['CoP', COLORS.cop, 'dot'],
];

export class TopView {
  constructor(canvas, { span = 1.4, tau = 0.3 } = {}) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.span = span; // metres across the smaller side
    this.tau = tau;
    this.centre = null;
    this.w = 1;
    this.h = 1;
  }

  // Places the canvas over rect (CSS px, page coordinates) and sizes its pixels.
  layout(rect, dpr) {
    const [x, y, w, h] = rect, s = this.canvas.style;
    s.left = `${x}px`; s.top = `${y}px`; s.width = `${w}px`; s.height = `${h}px`;
    const pw = Math.max(1, Math.round(w * dpr)), ph = Math.max(1, Math.round(h * dpr));
    if (this.canvas.width !== pw || this.canvas.height !== ph) { this.canvas.width = pw; this.canvas.height = ph; }
    this.w = w; this.h = h; this.dpr = dpr;
  }

  scale() {
    return Math.min(this.w, this.h) / this.span;
  }

  // World [x, y, (z)] -> CSS px [x, y] relative to this canvas.
  project(p) {
    const c = this.centre || [0, 0], k = this.scale();
    return [this.w / 2 - (p[1] - c[1]) * k, this.h / 2 - (p[0] - c[0]) * k];
  }

  draw(g, dt) {
    const target = polygonCentre(g.polygon) || g.safe?.centre || (g.soles.length ? polygonCentre(g.soles.flatMap((s) => s.corners)) : null);
    if (target) {
      if (!this.centre) this.centre = target.slice();
      const a = 1 - Math.exp(-Math.max(dt, 0) / this.tau);
      this.centre[0] += a * (target[0] - this.centre[0]);
      this.centre[1] += a * (target[1] - this.centre[1]);
    }
    const ctx = this.ctx;
    ctx.setTransform(this.dpr, 0, 0, this.dpr, 0, 0);
    ctx.fillStyle = '#f4f4f0';
    ctx.fillRect(0, 0, this.w, this.h);
    this.grid();
    const P = (p) => this.project(p);
    const path = (pts, close = true) => {
      ctx.beginPath();
      pts.forEach((p, i) => { const [x, y] = P(p); if (i) ctx.lineTo(x, y); else ctx.moveTo(x, y); });
      if (close) ctx.closePath();
    };
    ctx.lineJoin = 'round';
    ctx.setLineDash([4, 3]);
    for (const s of g.planned) {
      path(s.corners);
      ctx.strokeStyle = css(COLORS.planned); ctx.lineWidth = 1.5; ctx.stroke();
    }
    ctx.setLineDash([]);
    for (const s of g.soles) {
      path(s.corners);
      ctx.fillStyle = css(COLORS.sole, s.foot === 'left' ? 0.25 : 0.15); ctx.fill();
      ctx.strokeStyle = css(COLORS.sole); ctx.lineWidth = 1.5; ctx.stroke();
    }
    if (g.polygon.length > 2) {
      path(g.polygon);
      ctx.fillStyle = css(COLORS.support, 0.12); ctx.fill();
      ctx.strokeStyle = css(COLORS.support); ctx.lineWidth = 2; ctx.stroke();
    }
    if (g.safe) {
      path(circlePoints(g.safe));
      ctx.strokeStyle = css(COLORS.safe); ctx.lineWidth = 1.5; ctx.stroke();
    }
    const dot = (p, c, r = 4) => {
      if (!p) return;
      const [x, y] = P(p);
      ctx.beginPath(); ctx.arc(x, y, r, 0, 2 * Math.PI);
      ctx.fillStyle = css(c); ctx.fill();
      ctx.strokeStyle = 'rgba(0,0,0,0.6)'; ctx.lineWidth = 1; ctx.stroke();
    };
    for (const p of g.cop) dot(p, COLORS.cop, 3);
    dot(g.zmp, COLORS.zmp);
    dot(g.com, COLORS.com);
    dot(g.head, COLORS.head, 5);
    this.legend(g.cop.length > 0);
  }

  grid() {
    const ctx = this.ctx, k = this.scale(), c = this.centre || [0, 0];
    const half = this.span * Math.max(this.w, this.h) / Math.min(this.w, this.h) / 2 + 0.1;
    ctx.lineWidth = 1;
    for (let i = Math.floor((c[0] - half) * 10); i <= Math.ceil((c[0] + half) * 10); i++) {
      const y = this.h / 2 - (i / 10 - c[0]) * k;
      ctx.strokeStyle = i % 10 === 0 ? 'rgba(0,0,0,0.35)' : 'rgba(0,0,0,0.08)';
      ctx.beginPath(); ctx.moveTo(0, y); ctx.lineTo(this.w, y); ctx.stroke();
    }
    for (let i = Math.floor((c[1] - half) * 10); i <= Math.ceil((c[1] + half) * 10); i++) {
      const x = this.w / 2 - (i / 10 - c[1]) * k;
      ctx.strokeStyle = i % 10 === 0 ? 'rgba(0,0,0,0.35)' : 'rgba(0,0,0,0.08)';
      ctx.beginPath(); ctx.moveTo(x, 0); ctx.lineTo(x, this.h); ctx.stroke();
    }
  }

  legend(withCop) {
    const ctx = this.ctx, fs = Math.max(9, Math.min(12, Math.round(this.h / 22))), lh = fs + 3;
    const items = LEGEND.filter(([name]) => withCop || name !== 'CoP');
    ctx.font = `${fs}px system-ui, sans-serif`;
    const width = 18 + Math.max(...items.map(([n]) => ctx.measureText(n).width)) + 6;
    ctx.fillStyle = 'rgba(255,255,255,0.8)';
    ctx.fillRect(4, 4, width, items.length * lh + 6);
    items.forEach(([name, c, kind], i) => {
      const y = 7 + i * lh + lh / 2;
      ctx.strokeStyle = css(c); ctx.fillStyle = css(c); ctx.lineWidth = 2;
      if (kind === 'dot') { ctx.beginPath(); ctx.arc(14, y, 3.5, 0, 2 * Math.PI); ctx.fill(); }
      else if (kind === 'line') { ctx.beginPath(); ctx.moveTo(8, y); ctx.lineTo(20, y); ctx.stroke(); }
      else { ctx.strokeRect(9, y - 3.5, 10, 7); }
      ctx.fillStyle = '#222';
      ctx.textBaseline = 'middle';
      ctx.fillText(name, 24, y);
    });
    // Scale bar: 10 cm.
    const k = this.scale(), x0 = this.w - 10 - 0.1 * k, y0 = this.h - 10;
    ctx.strokeStyle = '#222'; ctx.lineWidth = 2;
    ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x0 + 0.1 * k, y0); ctx.stroke();
    ctx.fillStyle = '#222'; ctx.textBaseline = 'bottom';
    ctx.fillText('10 cm', x0, y0 - 3);
  }
}

function polygonCentre(pts) {
  if (!pts || !pts.length) return null;
  let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
  for (const [x, y] of pts) { x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y); }
  return [(x0 + x1) / 2, (y0 + y1) / 2];
}
