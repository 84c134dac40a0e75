// Live input (seed §4.3): the keys held, a gamepad (the browser's Gamepad API) and drags of the
// display's gizmo become the six axes in W that the station's HumanClient turns into a handle
// wrench; discrete keys become mode selections and actions. The bindings are in index.html's
// key table and docs/ui_protocol.md.
export const KEY_AXES = {
  KeyD: [0, 1], ArrowRight: [0, 1], KeyA: [0, -1], ArrowLeft: [0, -1],
  KeyW: [1, 1], ArrowUp: [1, 1], KeyS: [1, -1], ArrowDown: [1, -1],
  KeyR: [2, 1], PageUp: [2, 1], KeyF: [2, -1], PageDown: [2, -1],
  KeyI: [3, 1], KeyK: [3, -1], KeyU: [4, 1], KeyO: [4, -1], KeyJ: [5, 1], KeyL: [5, -1],
};
export const KEY_MODES = {
  Digit1: 'free', Digit2: 'free_freeze_position', Digit3: 'free_freeze_orientation', Digit4: 'freeze',
  Digit5: 'slide', Digit6: 'pivot', Digit7: 'push',
};
const KEEPALIVE_MS = 100;        // held axes are re-sent this often (the station zeroes stale ones after 1 s)
const GIZMO_FULL_M = 0.05;       // a gizmo dragged 5 cm away asks for full speed
const GIZMO_FULL_RAD = 0.5;
const DEADZONE = 0.12;           // gamepad sticks

export class Input {
  constructor(send, actions) {
    this.send = send;            // (message object) -> void
    this.actions = actions;      // {mode(name), grasp(), release(), insert(), finish(), resume(), abort(), clutchButton}
    this.keys = new Set();
    this.gizmo = null;           // {dp, rot} from Scene3D.gizmoOffset()
    this.clutchButton = false;
    this.last = JSON.stringify(null);
    this.lastSentMs = 0;
    this.onKeyProbe = null;      // (ms) called on a key that moves the tool (latency probes)
    window.addEventListener('keydown', (e) => this.keydown(e));
    window.addEventListener('keyup', (e) => { this.keys.delete(e.code); if (e.key === 'Shift') this.keys.delete('ShiftLeft'); });
    window.addEventListener('blur', () => this.keys.clear());
  }

  keydown(e) {
    if (e.target && (e.target.tagName === 'INPUT' || e.target.tagName === 'SELECT')) return;
    if (KEY_AXES[e.code] || ['ShiftLeft', 'ShiftRight', 'KeyX', 'KeyC'].includes(e.code)) {
      if (KEY_AXES[e.code] && !this.keys.has(e.code) && this.onKeyProbe) this.onKeyProbe(performance.now());
      this.keys.add(e.code);
      e.preventDefault();
      return;
    }
    if (e.repeat) return;
    const a = this.actions;
    if (KEY_MODES[e.code]) a.mode(KEY_MODES[e.code]);
    else if (e.code === 'KeyG') a.grasp();
    else if (e.code === 'KeyV') a.release();
    else if (e.code === 'KeyN') a.insert();
    else if (e.code === 'End') a.finish();
    else if (e.code === 'KeyY') a.resume();
    else if (e.code === 'Backspace' && e.shiftKey) a.abort();
    else if (e.code === 'KeyM') a.toggleGizmo();
    else if (e.code === 'KeyH') a.toggleHelp();
    else return;
    e.preventDefault();
  }

  speed(pad) {
    const fast = this.keys.has('ShiftLeft') || this.keys.has('ShiftRight') || pad?.fast;
    const fine = this.keys.has('KeyX');
    return fast ? 3 : fine ? 0.3 : 1;
  }

  readPad() {
    const pads = navigator.getGamepads ? [...navigator.getGamepads()].filter(Boolean) : [];
    if (!pads.length) return null;
    const p = pads[0];
    const dz = (v) => (Math.abs(v) < DEADZONE ? 0 : v);
    const ax = (i) => dz(p.axes[i] || 0);
    const pressed = (i) => !!(p.buttons[i] && p.buttons[i].pressed);
    const edges = this.padButtons || [];
    const now = p.buttons.map((b) => b.pressed);
    const rising = (i) => now[i] && !edges[i];
    if (rising(0)) this.actions.mode('slide');
    if (rising(1)) this.actions.mode('freeze');
    if (rising(2)) this.actions.mode('free');
    if (rising(3)) this.actions.mode('pivot');
    if (rising(9)) this.actions.finish();
    this.padButtons = now;
    return { axes: [ax(0), -ax(1), -ax(3), 0, 0, -ax(2)], clutch: pressed(4), fast: pressed(5) };
  }

  // The axes held now: keys, else the gamepad, else the gizmo.
  current() {
    const axes = [0, 0, 0, 0, 0, 0];
    for (const k of this.keys) {
      const b = KEY_AXES[k];
      if (b) axes[b[0]] = Math.max(-1, Math.min(1, axes[b[0]] + b[1]));
    }
    const pad = this.readPad();
    if (pad && axes.every((a) => a === 0)) pad.axes.forEach((v, i) => { axes[i] = v; });
    if (this.gizmo && axes.every((a) => a === 0)) {
      const g = this.gizmo;
      [g.dp.x, g.dp.y, g.dp.z].forEach((v, i) => { axes[i] = Math.max(-1, Math.min(1, v / GIZMO_FULL_M)); });
      [g.rot.x, g.rot.y, g.rot.z].forEach((v, i) => { axes[3 + i] = Math.max(-1, Math.min(1, v / GIZMO_FULL_RAD)); });
    }
    const clutch = this.keys.has('KeyC') || this.clutchButton || !!pad?.clutch;
    return { axes, speed: this.speed(pad), clutch };
  }

  // Called every INPUT_PERIOD_MS: sends the axes when they change, and as a keep-alive while held.
  poll(nowMs, enabled) {
    const held = enabled ? this.current() : { axes: [0, 0, 0, 0, 0, 0], speed: 1, clutch: false };
    const text = JSON.stringify(held);
    const moving = held.axes.some((a) => a !== 0) || held.clutch;
    if (text !== this.last || (moving && nowMs - this.lastSentMs > KEEPALIVE_MS)) {
      if (enabled || text !== this.last) this.send({ type: 'axes', ...held });
      this.last = text;
      this.lastSentMs = nowMs;
    }
    return held;
  }
}
