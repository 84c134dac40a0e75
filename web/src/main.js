// The operator station's browser display (docs/ui_protocol.md): connects to the station's
// WebSocket, builds the scene from "hello", shows every "frame", and sends the person's input and
// decisions while she holds the controls. window.teleprog exposes what the browser tests read.
import { Scene3D } from './scene3d.js';
import { Timeline, linkStatus } from './timeline.js';
import { Input } from './input.js';
import { Panel } from './panel.js';

// The mode pill in the operator's words: the buttons' names, not the protocol's identifiers.
const MODE_LABELS = { free_general: 'free', free_freeze_position: 'free, position frozen',
  free_freeze_orientation: 'free, orientation frozen', push_align: 'push (aligning)' };
const modeLabel = (m) => MODE_LABELS[m] ?? m;

const PROTOCOL_VERSION = 1;
const $ = (id) => document.getElementById(id);
const TIMELINE_PERIOD_MS = 200;  // the timeline's time axis needs no more than 5 redraws a second

// Sets an element's text only when it changes (a DOM write costs a layout).
function setText(id, text) {
  const e = $(id);
  if (e.textContent !== text) e.textContent = text;
}

const state = {
  hello: null, frame: null, client: 0, controller: 0, done: null, bytes: 0, messages: 0,
  alerts: [], errors: [], notices: [], linkPrev: [], keyLatencyMs: [], keyArrivalMs: [], probe: null, frames: 0,
  connected: false, startMs: performance.now(),
};
window.teleprog = state;

const scene = new Scene3D($('canvas'));
const timeline = new Timeline($('timeline'));
let socket = null;

function send(message) {
  if (socket && socket.readyState === WebSocket.OPEN) socket.send(JSON.stringify(message));
}

const haveControls = () => state.controller !== 0 && state.controller === state.client;

function beep() {
  try {
    const ctx = new (window.AudioContext || window.webkitAudioContext)();
    for (const [f, t] of [[880, 0], [660, 0.18], [880, 0.36]]) {
      const o = ctx.createOscillator(), g = ctx.createGain();
      o.frequency.value = f;
      g.gain.setValueAtTime(0.2, ctx.currentTime + t);
      g.gain.exponentialRampToValueAtTime(0.001, ctx.currentTime + t + 0.16);
      o.connect(g).connect(ctx.destination);
      o.start(ctx.currentTime + t);
      o.stop(ctx.currentTime + t + 0.17);
    }
    state.beeps = (state.beeps || 0) + 1;
  } catch (e) { /* no audio device: the banner says it */ }
}

const panel = new Panel(send, () => state);
const input = new Input(send, {
  mode: (m) => send({ type: 'mode', mode: m }),
  grasp: () => send({ type: 'grasp' }),
  release: () => send({ type: 'release' }),
  insert: () => panel.insertDialog(),
  finish: () => send({ type: 'finish' }),
  resume: () => send({ type: 'resume' }),
  abort: () => send({ type: 'abort' }),
  toggleGizmo: () => toggleGizmo(),
  toggleHelp: () => { $('keys').hidden = !$('keys').hidden; },
});
input.onKeyProbe = (ms) => {
  if (state.frame && !state.probe) state.probe = { t0: ms, p0: scene.project(state.frame.X_WE.p), X0: state.frame.X_WE.p.slice() };
};

function toggleGizmo() {
  const rotate = scene.gizmo.mode !== 'rotate';
  scene.gizmo.setMode(rotate ? 'rotate' : 'translate');
  $('gizmo-mode').textContent = `M gizmo: ${rotate ? 'rotate' : 'move'}`;
}

function showBanner(text) {
  $('banner-text').textContent = text;
  $('banner').hidden = false;
}

// The tool 0.1 mm away from where it was at the key press (latency probes).
const probeMoved = (f) => Math.hypot(...f.X_WE.p.map((v, i) => v - state.probe.X0[i])) > 1e-4;

function onFrame(f) {
  state.frame = f;
  state.frames += 1;
  // The key press to the first frame with the tool moved, as it arrives (before it is drawn): the
  // station's and the socket's part of the latency.
  if (state.probe && state.probe.arrivedMs === undefined && probeMoved(f)) state.probe.arrivedMs = performance.now() - state.probe.t0;
  const ev = f.events;
  timeline.take(ev.commands, f.t_s);
  if (ev.sensed_moves.length) scene.startMoves(ev.sensed_moves, performance.now());
  for (const a of ev.alerts) {
    state.alerts.push(a);
    if (a.severity === 'error') { showBanner(`Remote error: ${a.code}: ${a.message}`); beep(); }
    panel.notice(`${a.severity} ${a.code}: ${a.message}`, a.severity !== 'info');
  }
  if (ev.remote_error) {
    const e = ev.remote_error;
    state.remoteError = e;
    showBanner(`Remote error at command ${e.seq} (${e.op}): ${e.reason}. The station holds you and rolls the model back; then resume or abort.`);
    beep();
  }
  if (f.phase === 'joining' && state.lastPhase !== 'joining') {
    showBanner('The workcell is already at work on a mission this station did not start: holding you until the model is the workcell\'s (one round trip).');
  }
  const held = state.lastPhase && (state.lastPhase.startsWith('awaiting') || state.lastPhase === 'joining');
  if (f.phase === 'running' && held) $('banner').hidden = true;  // resumed, or joined
  state.lastPhase = f.phase;
  if (f.link.length && (!state.linkNow || f.link[0].sent_s !== state.linkNow[0].sent_s)) {
    state.linkPrev = state.linkNow || [];
    state.linkNow = f.link;
  }
}

function hud(f) {
  const p = f.X_WE.p.map((v) => v.toFixed(4)).join(', ');
  const lines = [
    `t ${f.t_s.toFixed(2)} s   phase ${f.phase}   ${haveControls() ? 'you hold the controls' : 'watching'}`,
    `E (${p}) m   held ${f.held || '—'}   device ${f.device_state}`,
    `contacts ${f.contacts.length}${f.contacts.map((c) => `  ${c.mo}/${c.env} ${c.type}`).join('')}`,
    `rendered force ${f.force_N.toFixed(2)} N   task frame ${f.task_frame.name}`,
    `ghost ${f.ghost ? `${f.ghost.controller}, reported ${(f.t_s - f.ghost.sent_s).toFixed(2)} s ago` : 'not yet'}`,
    `sent ${f.stats.commands_sent} cmds (${f.stats.streams_sent} streams), done ${f.stats.commands_executed}, errors ${f.stats.errors_detected}, recoveries ${f.recoveries}`,
  ];
  if (f.refusal) lines.push(`REFUSED: ${f.refusal}`);
  if (f.staged.length) lines.push(`sensed poses waiting (no contact to break): ${f.staged.map((s) => s.object).join(', ')}`);
  setText('hud', lines.join('\n'));
}

function updateBar() {
  const f = state.frame;
  setText('phase', state.done ? (state.done.success ? 'done ✓' : 'failed') : f ? f.phase : state.connected ? 'waiting' : 'disconnected');
  setText('mode', f ? modeLabel(f.mode) : '—');
  setText('clock', f ? `t = ${f.t_s.toFixed(1)} s` : '');
  if (state.hello) setText('link', linkStatus(state.linkNow, state.linkPrev, state.hello.link));
  const human = state.hello && state.hello.operator === 'human';
  setText('control', !human ? 'spectator (scripted plan)' : haveControls() ? 'Release the controls' : state.controller ? `client ${state.controller} has the controls` : 'Take the controls');
  $('control').disabled = !human || (state.controller !== 0 && !haveControls());
  for (const b of document.querySelectorAll('#modes button')) b.classList.toggle('active', !!f && (f.mode === b.dataset.mode || (b.dataset.mode === 'free' && f.mode === 'free_general')));
  $('resume').disabled = !(f && f.phase === 'awaiting_operator');
}

// Input on a timer of its own: the held axes keep flowing (and their keep-alives) however slowly
// the page draws.
const INPUT_PERIOD_MS = 20;
function inputLoop() {
  scene.gizmo.enabled = haveControls();
  scene.gizmo.getHelper().visible = haveControls();
  input.gizmo = scene.gizmoOffset();
  state.held = input.poll(performance.now(), haveControls());
}

function loop() {
  const now = performance.now();
  const f = state.frame;
  if (state.held) setText('speed', `speed: ${state.held.speed === 3 ? 'fast ×3' : state.held.speed < 1 ? 'fine ×0.3' : 'normal'}${state.held.clutch ? ' · CLUTCH' : ''}`);
  const fresh = f && f !== state.drawn;
  if (fresh) {
    scene.update(f, now);
    hud(f);
    state.drawn = f;
  }
  updateBar();
  if (fresh || scene.needsRender(now)) scene.render();  // on demand: a new frame, the camera or an animation
  if (f && state.probe) {
    if (probeMoved(f)) {  // the tool drawn moved
      state.keyLatencyMs.push(performance.now() - state.probe.t0);
      state.keyArrivalMs.push(state.probe.arrivedMs);
      state.probe = null;
    } else if (now - state.probe.t0 > 5000) state.probe = null;
  }
  if (now - (state.timelineMs || 0) > TIMELINE_PERIOD_MS) {
    timeline.draw(f ? f.t_s : 0);
    state.timelineMs = now;
  }
  state.renderedAtMs = performance.now();
  state.renderMs = state.renderedAtMs - now;  // this frame's work (tests: the display's own cost)
  state.rafs = (state.rafs || 0) + 1;
  requestAnimationFrame(loop);
}

function onMessage(text) {
  state.bytes += text.length;
  state.messages += 1;
  const m = JSON.parse(text);
  switch (m.type) {
    case 'hello':
      state.hello = m;
      state.client = m.client;
      state.controller = m.controller;
      $('scenario').textContent = `${m.scenario} · operator: ${m.operator === 'human' ? 'you' : 'scripted plan'}`;
      timeline.setLink(m.link);
      scene.build(m);
      panel.setScene(m.scene);
      send({ type: 'hello', version: PROTOCOL_VERSION });
      break;
    case 'frame': onFrame(m); break;
    case 'control': state.controller = m.controller; break;
    case 'scene': panel.setScene(m); break;
    case 'error': state.errors.push(m); panel.notice(`refused (${m.code}): ${m.message}`, true); break;
    case 'notice': state.notices.push(m); panel.notice(m.message, false); break;
    case 'done': state.done = m; panel.notice(m.summary, !m.success); break;
    case 'pong': state.pong = m; break;
    default: break;
  }
}

function connect() {
  const url = `${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/ws${location.search}`;
  socket = new WebSocket(url);
  socket.onopen = () => { state.connected = true; };
  socket.onmessage = (e) => onMessage(e.data);
  socket.onclose = () => { state.connected = false; };
}

$('control').onclick = () => send({ type: haveControls() ? 'release_control' : 'take_control' });
for (const b of document.querySelectorAll('#modes button')) b.onclick = () => send({ type: 'mode', mode: b.dataset.mode });
$('grasp').onclick = () => send({ type: 'grasp' });
$('release').onclick = () => send({ type: 'release' });
$('insert').onclick = () => panel.insertDialog();
$('finish').onclick = () => send({ type: 'finish' });
$('gizmo-mode').onclick = () => toggleGizmo();
$('resume').onclick = () => send({ type: 'resume' });
$('abort').onclick = () => send({ type: 'abort' });
$('banner-close').onclick = () => { $('banner').hidden = true; };
$('clutch').onpointerdown = () => { input.clutchButton = true; };
$('clutch').onpointerup = () => { input.clutchButton = false; };
$('clutch').onpointerleave = () => { input.clutchButton = false; };
$('canvas').addEventListener('click', (e) => {
  if (scene.dragging) return;
  const name = scene.pick(e.clientX, e.clientY);
  if (name) panel.inspect(name);
});
state.scene = scene;
state.timeline = timeline;
connect();
setInterval(inputLoop, INPUT_PERIOD_MS);
requestAnimationFrame(loop);
