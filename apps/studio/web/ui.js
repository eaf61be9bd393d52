// Small DOM and SVG helpers shared by the three views.
import { api } from './api.js';

const SVG_NS = 'http://www.w3.org/2000/svg';

/** Creates an element: el('div', {class: 'x', testid: 'y', onclick: f}, child, 'text', ...). */
export function el(tag, attrs = {}, ...children) {
  const node = document.createElement(tag);
  setAttrs(node, attrs);
  append(node, children);
  return node;
}

/** Creates an SVG element with attributes (numbers are written as they are). */
export function svg(tag, attrs = {}, ...children) {
  const node = document.createElementNS(SVG_NS, tag);
  setAttrs(node, attrs);
  append(node, children);
  return node;
}

function setAttrs(node, attrs) {
  for (const [k, v] of Object.entries(attrs)) {
    if (v === undefined || v === null || v === false) continue;
    if (k === 'testid') node.setAttribute('data-testid', v);
    else if (k.startsWith('on') && typeof v === 'function') node.addEventListener(k.slice(2), v);
    else if (k === 'text') node.textContent = v;
    else node.setAttribute(k, v === true ? '' : String(v));
  }
}

function append(node, children) {
  for (const c of children.flat()) {
    if (c === null || c === undefined || c === false) continue;
    node.append(c instanceof Node ? c : document.createTextNode(String(c)));
  }
}

/** Looks up an element of the page by its data-testid. */
export function byTestId(id, root = document) {
  return root.querySelector(`[data-testid="${id}"]`);
}

/** Replaces the children of `node`. */
export function fill(node, ...children) {
  node.replaceChildren();
  append(node, children);
  return node;
}

/** A <select> with options [{value, label}] (or plain strings). */
export function select(testid, options, value) {
  const s = el('select', { testid });
  setOptions(s, options, value);
  return s;
}

export function setOptions(s, options, value) {
  s.replaceChildren(
    ...options.map((o) => {
      const opt = typeof o === 'object' ? o : { value: o, label: o };
      return el('option', { value: opt.value, text: opt.label });
    }),
  );
  if (value !== undefined && options.some((o) => String(typeof o === 'object' ? o.value : o) === String(value)))
    s.value = String(value);
}

/** A labelled form row. */
export function field(label, control, hint) {
  return el('label', { class: 'field' }, el('span', { class: 'field-label', text: label }), control,
            hint ? el('span', { class: 'hint', text: hint }) : null);
}

/** The error box of a view: shows the API's message, or hides when cleared. */
export function errorBox(testid) {
  const box = el('div', { class: 'error', testid, role: 'alert', hidden: true });
  return {
    node: box,
    show(err) {
      const msg = err && err.code && err.message !== undefined
        ? `${err.status ? err.status + ' ' : ''}${err.code}: ${err.message}`
        : String(err && err.message ? err.message : err);
      fill(box, el('span', { class: 'error-text', testid: `${testid}-text`, text: msg }),
           el('button', { class: 'close', title: 'dismiss', text: '×', onclick: () => (box.hidden = true) }));
      box.hidden = false;
    },
    clear() {
      box.hidden = true;
      box.replaceChildren();
    },
  };
}

/** Formats a number with `d` decimals ("–" for null). */
export function num(v, d = 2) {
  return v === null || v === undefined || Number.isNaN(v) ? '–' : Number(v).toFixed(d);
}

/** Formats an image point [x, y] as "(0.30, 0.34)". */
export function pt(p) {
  return Array.isArray(p) ? `(${num(p[0])}, ${num(p[1])})` : '–';
}

/** Reads a local file chosen in an <input type=file> as text. */
export function readFileText(file) {
  return new Promise((resolve, reject) => {
    const r = new FileReader();
    r.onload = () => resolve(String(r.result));
    r.onerror = () => reject(new Error(`cannot read ${file.name}`));
    r.readAsText(file);
  });
}

/** Maps a client (mouse) position to the user coordinates of an SVG element. */
export function svgPoint(svgNode, clientX, clientY) {
  const p = svgNode.createSVGPoint();
  p.x = clientX;
  p.y = clientY;
  return p.matrixTransform(svgNode.getScreenCTM().inverse());
}

/** Footprint outline of a scene object (shape box/cylinder, size_m, pose {x, y, yaw}) in its frame. */
export function footprintPolygon(o) {
  const [sx, sy] = o.size_m;
  const { x, y } = o.pose;
  const yaw = o.pose.yaw ?? o.pose.yaw_rad ?? 0;
  const c = Math.cos(yaw);
  const s = Math.sin(yaw);
  return [[-sx / 2, -sy / 2], [sx / 2, -sy / 2], [sx / 2, sy / 2], [-sx / 2, sy / 2]].map(
    ([u, v]) => [x + c * u - s * v, y + s * u + c * v]);
}

/**
 * The reasoner controls shared by the Table and House views: kind (from /api/info), OpenAI-compatible
 * endpoint (base URL, model), replay file (a .jsonl under the data folders).
 */
export function reasonerControls(prefix, kinds) {
  const kind = select(`${prefix}-reasoner`, kinds.length ? kinds : ['heuristic'], 'heuristic');
  const baseUrl = el('input', { type: 'url', testid: `${prefix}-base-url`, value: 'http://127.0.0.1:8000/v1',
                                 placeholder: 'http://host:port/v1' });
  const model = el('input', { type: 'text', testid: `${prefix}-model`, placeholder: 'served model name' });
  const listId = `${prefix}-replay-files`;
  const replayPath = el('input', { type: 'text', testid: `${prefix}-replay-path`, list: listId,
                                    placeholder: '/abs/path/recorded.jsonl' });
  const replayList = el('datalist', { id: listId });
  const openai = el('div', { class: 'sub' }, field('base URL', baseUrl), field('model', model));
  const replay = el('div', { class: 'sub' }, field('replay file', replayPath), replayList);
  let filesLoaded = false;
  const update = () => {
    openai.hidden = kind.value !== 'openai';
    replay.hidden = kind.value !== 'replay';
    if (kind.value === 'replay' && !filesLoaded) {
      filesLoaded = true;
      api('/api/files?ext=.jsonl')
        .then((r) => fill(replayList, ...r.files.map((f) => el('option', { value: f.path }))))
        .catch(() => (filesLoaded = false));
    }
  };
  kind.addEventListener('change', update);
  update();
  return {
    node: el('div', {}, field('reasoner', kind), openai, replay),
    value() {
      if (kind.value === 'openai') return { kind: 'openai', base_url: baseUrl.value.trim(), model: model.value.trim() };
      if (kind.value === 'replay') return { kind: 'replay', path: replayPath.value.trim() };
      return { kind: kind.value };
    },
  };
}

/** Marks a value as good (true), bad (false) or neutral: a coloured badge. */
export function badge(text, good, testid) {
  return el('span', { class: `badge ${good === true ? 'good' : good === false ? 'bad' : ''}`, testid, text });
}
