// The timeline of command streams (seed §4.10): every command from generated -> sent -> expected
// arrival (sent + the link's uplink delay) -> accepted -> started -> done / failed / discarded, on
// a mission-time axis with "now" and "now − τ" marked, so the operator sees how far ahead of the
// remote robot she works; the link's status underneath (LinkStatistics).
const STATE_COLOR = {
  queued: '#6b7685', sent: '#5b8fd6', accepted: '#8f7fe0', started: '#e0b040', done: '#46c07a',
  failed: '#e04848', rejected: '#e04848', discarded: '#9a6060', dropped: '#7a5050',
};
const WINDOW_BEFORE_S = 40, WINDOW_AFTER_S = 6;

export class Timeline {
  constructor(canvas) {
    this.canvas = canvas;
    this.commands = new Map();  // seq -> {seq, stream_id, op, state, submitted_s, sent_s, accepted_s, started_s, finished_s, reason}
    this.link = [];
    this.upDelay = 0;
    this.downDelay = 0;
  }

  setLink(link) {
    this.upDelay = link.uplink.delay_s;
    this.downDelay = link.downlink.delay_s;
  }

  // Command state changes of a frame (t_s: when the station saw them).
  take(changes, t_s) {
    for (const c of changes) {
      const prev = this.commands.get(c.seq) || {};
      const rec = { ...prev, ...c };
      if (c.state === 'accepted' && prev.accepted_s === undefined) rec.accepted_s = t_s;
      if (prev.accepted_s !== undefined) rec.accepted_s = prev.accepted_s;
      rec.seen = prev.seen || {};
      rec.seen[c.state] = rec.seen[c.state] ?? t_s;
      this.commands.set(c.seq, rec);
    }
  }

  counts() {
    const n = {};
    for (const c of this.commands.values()) n[c.state] = (n[c.state] || 0) + 1;
    return n;
  }

  draw(now) {
    const c = this.canvas, ctx = c.getContext('2d');
    const w = c.clientWidth, h = c.clientHeight;
    if (c.width !== w || c.height !== h) { c.width = w; c.height = h; }
    ctx.fillStyle = '#161a20';
    ctx.fillRect(0, 0, w, h);
    const left = 70, right = w - 10, top = 18, bottom = h - 36;
    // Mission time starts at 0: until the window is full, "now" walks right from the left edge.
    const t0 = Math.max(-1, now - WINDOW_BEFORE_S), t1 = t0 + WINDOW_BEFORE_S + WINDOW_AFTER_S;
    const X = (t) => left + (t - t0) / (t1 - t0) * (right - left);
    ctx.font = '11px system-ui';
    ctx.fillStyle = '#8d99a8';
    for (let t = Math.ceil(t0 / 5) * 5; t <= t1; t += 5) {
      ctx.fillRect(X(t), bottom, 1, 4);
      ctx.fillText(`${t.toFixed(0)} s`, X(t) - 10, bottom + 15);
    }
    const tau = this.upDelay;
    // "now" to the right of its line, "now − τ" ending left of its own: they never overlap, however short τ.
    for (const [t, label, color, align, dx] of [[now, 'now', '#ffffff', 'left', 3], [now - tau, 'now − τ', '#46c8ff', 'right', -3]]) {
      ctx.fillStyle = color;
      ctx.fillRect(X(t), top - 6, 1, bottom - top + 6);
      ctx.textAlign = align;
      ctx.fillText(label, X(t) + dx, top - 6 + 10);
    }
    ctx.textAlign = 'left';
    const recent = [...this.commands.values()].filter((k) => (k.finished_s < 0 || k.finished_s === undefined || k.finished_s > t0) && k.submitted_s < t1)
      .sort((a, b) => a.seq - b.seq).slice(-24);
    const rowH = Math.max(4, Math.min(12, (bottom - top) / Math.max(1, recent.length)));
    recent.forEach((k, i) => {
      const y = top + i * rowH;
      const end = k.finished_s >= 0 ? k.finished_s : now;
      const sent = k.sent_s >= 0 ? k.sent_s : null;
      ctx.fillStyle = '#2a3039';
      ctx.fillRect(X(k.submitted_s), y + 1, Math.max(1, X(end) - X(k.submitted_s)), rowH - 2);
      if (sent !== null) {  // in flight: sent -> expected arrival
        ctx.fillStyle = '#33507a';
        ctx.fillRect(X(sent), y + 1, Math.max(1, X(sent + this.upDelay) - X(sent)), rowH - 2);
        ctx.fillStyle = '#9fc3ff';
        ctx.fillRect(X(sent + this.upDelay), y, 1, rowH);
      }
      if (k.started_s >= 0) {
        ctx.fillStyle = STATE_COLOR.started;
        ctx.fillRect(X(k.started_s), y + 1, Math.max(2, X(end) - X(k.started_s)), rowH - 2);
      }
      ctx.fillStyle = STATE_COLOR[k.state] || '#999';
      ctx.fillRect(X(end) - 3, y + 1, 4, rowH - 2);
      if (rowH >= 6) {
        ctx.fillStyle = '#c8d0da';
        ctx.font = `${Math.min(11, rowH + 1)}px system-ui`;
        ctx.fillText(`${k.seq} ${k.op}`, 4, y + rowH - 1);
        ctx.font = '11px system-ui';
      }
    });
    const n = this.counts();
    ctx.fillStyle = '#c8d0da';
    let x = left;
    for (const s of Object.keys(STATE_COLOR)) {
      if (!n[s]) continue;
      ctx.fillStyle = STATE_COLOR[s];
      ctx.fillRect(x, h - 14, 9, 9);
      ctx.fillStyle = '#c8d0da';
      ctx.fillText(`${s} ${n[s]}`, x + 12, h - 6);
      x += 90;
    }
  }
}

// One line of link status from the LinkStatistics of both directions (and their previous values
// for the bandwidth in use).
export function linkStatus(stats, previous, profile) {
  if (!stats || !stats.length) return `${profile.name}: τ ${profile.uplink.delay_s.toFixed(2)} s (no statistics yet)`;
  const parts = [];
  for (const s of stats) {
    const p = previous.find((q) => q.direction === s.direction);
    const dt = p ? s.sent_s - p.sent_s : 0;
    const bps = p && dt > 0 ? 8 * (s.bytes_delivered - p.bytes_delivered) / dt : 0;
    const queue = s.offered - s.delivered - s.dropped_loss - s.dropped_queue - s.dropped_outage;
    const arrow = s.direction === 'uplink' ? '↑' : '↓';
    parts.push(`${arrow} ${s.mean_latency_s.toFixed(2)} s, ${(bps / 1000).toFixed(1)} kbit/s, in flight ${Math.max(0, queue)}, lost ${s.dropped_loss}, queue drops ${s.dropped_queue}, outage drops ${s.dropped_outage}`);
  }
  return `${profile.name}: ${parts.join(' · ')}`;
}
