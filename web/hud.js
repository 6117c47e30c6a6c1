// The HUD: connection, phase, steps, time, the six input axes, health flags, and the view-mode
// playback controls. Updated every frame; DOM writes only when a text changes.

const AXES = ['x', 'y', 'z', 'roll', 'pitch', 'yaw'];
const $ = (id) => document.getElementById(id);

function setText(el, text) {
  if (el && el.textContent !== text) el.textContent = text;
}

function setFlag(el, text, level) {
  setText(el, text);
  const cls = `flag ${level}`;
  if (el && el.className !== cls) el.className = cls;
}

// A counter is "warn" for `holdMs` after it last grew.
class Rising {
  constructor(holdMs = 3000) { this.holdMs = holdMs; this.value = null; this.at = -Infinity; }
  level(v, now) {
    if (this.value !== null && v > this.value) this.at = now;
    this.value = v;
    return now - this.at < this.holdMs ? 'warn' : 'ok';
  }
}

export class Hud {
  constructor(config) {
    this.config = config;
    this.rising = { refused: new Rising(), clients: new Rising(), late: new Rising() };
    const axes = $('axes');
    this.bars = AXES.map((name, i) => {
      const row = document.createElement('div');
      row.className = 'axis';
      row.innerHTML = `<span class="name">${name}</span><span class="track"><span class="fill"></span><span class="mine"></span></span><span class="value"></span>`;
      row.dataset.axis = String(i);
      row.id = `axis-${name}`;
      axes.appendChild(row);
      return { row, fill: row.querySelector('.fill'), mine: row.querySelector('.mine'), value: row.querySelector('.value') };
    });
    setText($('mode'), `${config.mode || 'live'} · ${config.robot || '?'} · ${config.world || '?'}`);
    this.onPlayback = () => {};
    if (config.mode === 'view') this.setupPlayback();
  }

  setupPlayback() {
    $('playback').hidden = false;
    const v = this.config.view || {}, slider = $('slider'), speed = $('speed');
    slider.min = String(v.start_s ?? 0);
    slider.max = String(v.end_s ?? 60);
    slider.step = '0.01';
    slider.value = slider.min;
    this.dragging = false;
    this.holdUntil = 0;
    let lastSeek = 0;
    const seek = () => {
      this.holdUntil = performance.now() + 400;
      this.onPlayback('seek', Number(slider.value), Number(speed.value));
    };
    slider.addEventListener('pointerdown', () => { this.dragging = true; });
    for (const ev of ['pointerup', 'pointercancel']) slider.addEventListener(ev, () => { this.dragging = false; });
    // While dragging, seek at most every 100 ms; always on release.
    slider.addEventListener('input', () => {
      this.dragging = true;
      const now = performance.now();
      if (now - lastSeek > 100) { lastSeek = now; seek(); }
    });
    slider.addEventListener('change', () => {
      this.dragging = false;
      seek();
    });
    $('play').addEventListener('click', () => {
      const playing = this.viewStatus ? this.viewStatus.playing : false;
      this.onPlayback(playing ? 'pause' : 'play', Number(slider.value), Number(speed.value));
    });
    speed.addEventListener('change', () => this.onPlayback('speed', Number(slider.value), Number(speed.value)));
  }

  // Enables the playback controls only when they can publish.
  setCanPublish(ok) {
    for (const id of ['play', 'speed', 'slider']) {
      const el = $(id);
      if (el && el.disabled === ok) el.disabled = !ok;
    }
  }

  update(d, now) {
    const st = d.state;
    setText($('status'), d.statusText);
    const s = $('status');
    if (s.dataset.state !== d.statusState) s.dataset.state = d.statusState;
    setText($('token-note'), d.tokenNote);
    setText($('phase'), st ? `${st.phase} (${st.support})` : '—');
    setText($('steps'), st ? String(st.steps) : '—');
    const t = st ? st.time : d.timeNs !== null ? d.timeNs / 1e9 : null;
    setText($('time'), t !== null ? `${t.toFixed(2)} s` : '—');

    const raw = d.inputRaw ? d.inputRaw.axes : null;
    this.bars.forEach((b, i) => {
      const v = raw ? raw[i] : null;
      const x = Number.isFinite(v) ? Math.max(-1, Math.min(1, v)) : 0;
      b.fill.style.left = `${50 + Math.min(0, x) * 50}%`;
      b.fill.style.width = `${Math.abs(x) * 50}%`;
      b.mine.style.left = `${50 + (d.localAxes[i] || 0) * 50}%`;
      setText(b.value, v === null || v === undefined ? '—' : Number.isFinite(v) ? v.toFixed(2) : 'NaN');
    });

    this.health(d.health, d.healthAt, now);
    this.playback(d.viewStatus);
    setText($('message'), d.message || '');
  }

  health(h, at, now) {
    const ids = ['health-watchdog', 'health-refused', 'health-refused-clients', 'health-late', 'health-fall', 'health-viewers'];
    if (this.config.mode === 'view') {
      for (const id of ids) setFlag($(id), `${$(id).dataset.label}: n/a (view)`, 'off');
      return;
    }
    if (!h) {
      for (const id of ids) setFlag($(id), `${$(id).dataset.label}: —`, 'off');
      return;
    }
    const stale = now - at > 1000 ? ' (stale)' : '';
    setFlag($('health-watchdog'), h.input_fresh ? `watchdog: input fresh (${h.source})` : `watchdog: input not fresh · trips ${h.watchdog_trips}`, h.input_fresh ? 'ok' : 'warn');
    setFlag($('health-refused'), `refused input: ${h.refused}`, this.rising.refused.level(h.refused, now));
    setFlag($('health-refused-clients'), `refused clients: ${h.refused_clients}`, this.rising.clients.level(h.refused_clients, now));
    const worst = Number.isFinite(h.worst_tick_ms) ? ` · worst ${h.worst_tick_ms.toFixed(2)} ms` : '';
    setFlag($('health-late'), `late ticks: ${h.late_ticks}${worst}`, this.rising.late.level(h.late_ticks, now));
    const rapier = this.config.world === 'rapier';
    setFlag($('health-fall'), h.fell ? 'fall: FELL' : rapier ? 'fall: no' : 'fall: n/a (kinematic)', h.fell ? 'bad' : rapier ? 'ok' : 'off');
    setFlag($('health-viewers'), `viewers: ${h.viewers}${stale}`, stale ? 'warn' : 'ok');
  }

  playback(vs) {
    if (this.config.mode !== 'view') return;
    this.viewStatus = vs;
    if (!vs) return;
    const slider = $('slider'), speed = $('speed');
    if (Number.isFinite(vs.start) && slider.min !== String(vs.start)) slider.min = String(vs.start);
    if (Number.isFinite(vs.end) && slider.max !== String(vs.end)) slider.max = String(vs.end);
    // After a seek, the status needs a moment to report the new time.
    if (!this.dragging && performance.now() > this.holdUntil) slider.value = String(vs.time);
    if (document.activeElement !== speed && Number(speed.value) !== vs.speed && [...speed.options].some((o) => Number(o.value) === vs.speed)) {
      speed.value = String(vs.speed);
    }
    setText($('play'), vs.playing ? 'pause' : 'play');
    setText($('view-time'), `${Number(vs.time).toFixed(2)} / ${Number(vs.end).toFixed(2)} s`);
  }
}
