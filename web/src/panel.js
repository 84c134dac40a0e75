// The side panel: click-to-inspect objects and the on-line task dialogue (seed §4.7: toggle
// movable / pushable, add or remove wanted / unwanted pairs; the station validates like the
// scenario file and answers with a notice or an error), the insert request, notices.
const $ = (id) => document.getElementById(id);

function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  Object.assign(e, attrs);
  for (const c of children) e.append(c);
  return e;
}

export class Panel {
  constructor(send, getState) {
    this.send = send;
    this.getState = getState;
    this.scene = { objects: [], wanted: [], unwanted: [] };
    this.selected = null;
  }

  setScene(scene) {
    // "hello" carries shapes too; keep the task information.
    this.scene = { objects: scene.objects.map((o) => ({ name: o.name, fixed: o.fixed, movable: o.movable, pushable: o.pushable, friction: o.friction })),
      wanted: scene.wanted, unwanted: scene.unwanted };
    if (this.selected) this.inspect(this.selected);
  }

  notice(text, error) {
    const box = $('notices');
    box.prepend(el('div', { className: error ? 'error' : '', textContent: text }));
    while (box.children.length > 8) box.lastChild.remove();
  }

  inspect(name) {
    this.selected = name;
    const o = this.scene.objects.find((x) => x.name === name);
    const st = this.getState();
    const body = $('inspect-body');
    body.replaceChildren();
    if (!o) { body.textContent = name; return; }
    const f = st.frame;
    const b = f && f.bodies.find((x) => x.name === name);
    const pose = b ? `p (${b.X_WO.p.map((v) => v.toFixed(4)).join(', ')}) m\nq (${b.X_WO.q.map((v) => v.toFixed(3)).join(', ')})` : '';
    body.append(el('div', { innerHTML: `<b>${name}</b> ${o.fixed ? 'fixed' : ''} friction ${o.friction}` }), el('pre', { textContent: pose }));
    const tool = st.hello && name === st.hello.tool;
    const flag = (key, label) => {
      const box = el('input', { type: 'checkbox', checked: o[key], disabled: tool, id: `flag-${key}` });
      box.onchange = () => this.send({ type: 'task_edit', edit: 'set_flags', object: name,
        movable: key === 'movable' ? box.checked : o.movable, pushable: key === 'pushable' ? box.checked : o.pushable });
      return el('label', {}, box, ` ${label}`);
    };
    body.append(flag('movable', 'movable (can be grasped)'), flag('pushable', 'pushable'));
    const pairs = el('div', { className: 'pairs' });
    for (const list of ['wanted', 'unwanted']) {
      for (const [a, c] of this.scene[list]) {
        if (a !== name && c !== name) continue;
        const x = el('button', { textContent: 'remove' });
        x.onclick = () => this.send({ type: 'task_edit', edit: `remove_${list}`, pair: [a, c] });
        pairs.append(el('div', {}, `${list}: ${a} / ${c}`, x));
      }
    }
    const others = el('select', { id: 'pair-other' });
    for (const x of this.scene.objects) if (x.name !== name) others.append(el('option', { value: x.name, textContent: x.name }));
    const add = (list) => {
      const btn = el('button', { textContent: `add ${list}` });
      btn.onclick = () => this.send({ type: 'task_edit', edit: `add_${list}`, pair: [name, others.value] });
      return btn;
    };
    body.append(el('div', { textContent: this.scene.wanted.length || this.scene.unwanted.length ? 'collision lists:' : 'collision lists: the defaults (§4.7)' }), pairs,
      others.options.length ? el('div', {}, 'pair with ', others, ' ', add('wanted'), add('unwanted'))
        : el('div', { textContent: 'no other object to pair it with' }));
  }

  insertDialog() {
    const hole = window.prompt('Insert the held peg into which hole (feature label)?', 'fixture_hole');
    if (!hole) return;
    const depth = Number(window.prompt('Depth [m]?', '0.02'));
    const clearance = Number(window.prompt('Radial clearance [m]?', '0.0005'));
    this.send({ type: 'insert', hole, depth_m: depth, clearance_m: clearance });
  }
}
