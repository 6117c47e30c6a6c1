// Keyboard and gamepad to the six axes [x, y, z, roll, pitch, yaw] in [-1, 1]
// (x forward, y left, z up, roll + tilts right, pitch + nose down, yaw + to the left).

// KeyboardEvent.code -> [axis, sign]; the keys of `headsteer mouse --keyboard`.
export const KEYS = {
  KeyW: [0, 1], KeyS: [0, -1],
  KeyA: [1, 1], KeyD: [1, -1],
  KeyR: [2, 1], KeyF: [2, -1],
  KeyQ: [3, -1], KeyE: [3, 1],
  ArrowUp: [4, -1], ArrowDown: [4, 1],
  ArrowLeft: [5, 1], ArrowRight: [5, -1],
};

export const DEAD_ZONE = 0.12;

// Dead zone, rescaled so full deflection still reaches 1.
export function deadZone(v, dz = DEAD_ZONE) {
  if (!Number.isFinite(v)) return 0;
  const a = Math.abs(v);
  return a <= dz ? 0 : (Math.sign(v) * Math.min(1, (a - dz) / (1 - dz)));
}

const clamp = (v) => Math.max(-1, Math.min(1, v));

// Axes of a standard-mapping pad (W3C Gamepad "standard" layout).
export function gamepadAxes(pad) {
  const ax = (i) => deadZone(pad.axes[i] ?? 0);
  const btn = (i) => {
    const b = pad.buttons[i];
    return b ? deadZone(typeof b === 'object' ? (b.value || (b.pressed ? 1 : 0)) : b) : 0;
  };
  return [
    -ax(1), // left stick up: forward
    -ax(0), // left stick left: left
    btn(7) - btn(6), // RT up, LT down
    btn(5) - btn(4), // RB tilt right, LB tilt left
    ax(3), // right stick up (negative): pitch - (look up)
    -ax(2), // right stick left: yaw + (turn left)
  ];
}

export class Input {
  constructor(target = window) {
    this.held = new Set();
    this.pad = null; // id of the pad in use
    this.padNote = '';
    this.onKey = () => {}; // non-axis keys (V)
    target.addEventListener('keydown', (e) => this.keydown(e));
    target.addEventListener('keyup', (e) => this.held.delete(e.code));
    target.addEventListener('blur', () => this.releaseAll());
    document.addEventListener('visibilitychange', () => {
      if (document.visibilityState !== 'visible') this.releaseAll();
    });
  }

  keydown(e) {
    const el = e.target;
    // The view-mode controls keep their own keys (a focused slider uses the arrows).
    if (el && (el.tagName === 'INPUT' || el.tagName === 'SELECT' || el.tagName === 'TEXTAREA')) return;
    if (e.ctrlKey || e.metaKey || e.altKey) return; // Ctrl+W must not also drive forward
    if (KEYS[e.code]) {
      e.preventDefault();
      if (!e.repeat) this.held.add(e.code);
      return;
    }
    if (!e.repeat) this.onKey(e.code);
  }

  releaseAll() {
    this.held.clear();
  }

  keyboardAxes() {
    const axes = [0, 0, 0, 0, 0, 0];
    for (const code of this.held) {
      const [axis, sign] = KEYS[code];
      axes[axis] += sign; // both keys of an axis cancel
    }
    return axes;
  }

  // The first connected pad with the standard mapping (others have no defined layout).
  gamepad() {
    const pads = (navigator.getGamepads && navigator.getGamepads()) || [];
    let other = null;
    for (const p of pads) {
      if (!p || !p.connected) continue;
      if (p.mapping === 'standard') { this.pad = p.id; this.padNote = p.id; return p; }
      other = other || p;
    }
    this.pad = null;
    this.padNote = other ? `${other.id} (no standard mapping, ignored)` : '';
    return null;
  }

  // Keyboard + gamepad, clamped to [-1, 1]; reads the gamepad now.
  axes() {
    const k = this.keyboardAxes(), pad = this.gamepad();
    const g = pad ? gamepadAxes(pad) : [0, 0, 0, 0, 0, 0];
    return k.map((v, i) => clamp(v + g[i]));
  }
}
