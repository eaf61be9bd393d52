// The table's top view: the world scene in the table frame T (x right, y away from the robot, drawn
// up), object footprints, the refined target layout of a step, and dragging objects to new poses.
import { svg, svgPoint, footprintPolygon, num } from './ui.js';

const MARGIN_M = 0.06;

/** A stable colour per category. */
export function categoryColour(category) {
  let h = 0;
  for (const ch of String(category)) h = (h * 31 + ch.charCodeAt(0)) % 360;
  return `hsl(${h} 60% 55%)`;
}

const toSvg = ([x, y]) => [x, -y];
const pointsAttr = (poly) => poly.map((p) => toSvg(p).map((v) => v.toFixed(4)).join(',')).join(' ');

/** Depth of an object in its stack (0 on the table). */
function stackDepth(objects, o) {
  const byId = new Map(objects.map((x) => [x.id, x]));
  let d = 0;
  let cur = o;
  while (cur && cur.on && byId.has(cur.on) && d < objects.length) {
    cur = byId.get(cur.on);
    d += 1;
  }
  return d;
}

/** The ids of `id` and of everything standing on it, directly or not. */
function stackOf(objects, id) {
  const ids = new Set([id]);
  let grew = true;
  while (grew) {
    grew = false;
    for (const o of objects) {
      if (o.on && ids.has(o.on) && !ids.has(o.id)) {
        ids.add(o.id);
        grew = true;
      }
    }
  }
  return ids;
}

/**
 * Draws `scene` ({table: {polygon}, objects}) into the <svg> `node`. Options: `plan` (a step's
 * [{object, outline_to, from, to}]), `draggable` (objects with `on` null can be dragged), `onMove(id,
 * dx, dy)` called once a drag ends with the displacement in metres (the object and its stack move).
 */
export function drawTopView(node, scene, { plan = null, draggable = false, onMove = null } = {}) {
  node.replaceChildren();
  if (!scene || !scene.table) return;
  const poly = scene.table.polygon || [];
  const xs = poly.map((p) => p[0]);
  const ys = poly.map((p) => p[1]);
  const x0 = Math.min(...xs) - MARGIN_M;
  const x1 = Math.max(...xs) + MARGIN_M;
  const y0 = Math.min(...ys) - MARGIN_M;
  const y1 = Math.max(...ys) + MARGIN_M;
  node.setAttribute('viewBox', `${x0} ${-y1} ${x1 - x0} ${y1 - y0}`);
  node.setAttribute('preserveAspectRatio', 'xMidYMid meet');

  node.append(svg('polygon', { class: 'table-top', points: pointsAttr(poly) }));
  // The robot stands at the front edge (small y): a marker below the table.
  node.append(svg('text', { class: 'robot-label', x: (x0 + x1) / 2, y: -(y0 + 0.015), 'text-anchor': 'middle',
                            text: 'robot ↓' }));

  const objects = scene.objects || [];
  const order = [...objects].sort((a, b) => stackDepth(objects, a) - stackDepth(objects, b));
  const groups = new Map();
  for (const o of order) {
    const depth = stackDepth(objects, o);
    const canDrag = draggable && !o.on;
    const g = svg('g', { class: `object${canDrag ? ' draggable' : ''}${o.on ? ' stacked' : ''}`,
                         'data-testid': `topview-object-${o.id}`, 'data-id': o.id });
    const colour = categoryColour(o.category);
    const shape = o.shape === 'cylinder'
      ? svg('circle', { cx: o.pose.x, cy: -o.pose.y, r: o.size_m[0] / 2 - depth * 0.004, fill: colour })
      : svg('polygon', { points: pointsAttr(footprintPolygon(o)), fill: colour });
    const title = svg('title', { text: `${o.id} (${o.category}) at (${num(o.pose.x, 3)}, ${num(o.pose.y, 3)}) m` +
                                       `${o.on ? ', on ' + o.on : ''}${canDrag ? ' — drag to move' : ''}` });
    g.append(shape, title,
             svg('text', { class: 'object-label', x: o.pose.x, y: -o.pose.y + 0.01 * depth, 'text-anchor': 'middle',
                           'dominant-baseline': 'middle', text: o.id }));
    node.append(g);
    groups.set(o.id, g);
  }

  if (plan && plan.length) {
    const layer = svg('g', { class: 'plan', 'data-testid': 'topview-plan' });
    for (const m of plan) {
      if (m.outline_to && m.outline_to.length)
        layer.append(svg('polygon', { class: 'plan-outline', points: pointsAttr(m.outline_to) },
                         svg('title', { text: `${m.object}: target ${m.to ? m.to.map((v) => num(v, 3)).join(', ') : ''}` })));
      if (m.from && m.to && (Math.abs(m.from[0] - m.to[0]) > 1e-4 || Math.abs(m.from[1] - m.to[1]) > 1e-4))
        layer.append(svg('line', { class: 'plan-arrow', x1: m.from[0], y1: -m.from[1], x2: m.to[0], y2: -m.to[1],
                                   'marker-end': 'url(#tv-arrowhead)' }));
    }
    node.append(svg('defs', {}, svg('marker', { id: 'tv-arrowhead', viewBox: '0 0 10 10', refX: 9, refY: 5, markerWidth: 5,
                                                markerHeight: 5, orient: 'auto-start-reverse' },
                                        svg('path', { d: 'M0,0 L10,5 L0,10 z', class: 'arrowhead' }))));
    node.append(layer);
  }

  if (draggable && onMove) enableDrag(node, objects, groups, onMove);
}

function enableDrag(node, objects, groups, onMove) {
  let drag = null;
  node.onpointerdown = (ev) => {
    const g = ev.target.closest('g.object.draggable');
    if (!g) return;
    const start = svgPoint(node, ev.clientX, ev.clientY);
    drag = { id: g.dataset.id, start, dx: 0, dy: 0, stack: [...stackOf(objects, g.dataset.id)].map((id) => groups.get(id)) };
    for (const m of drag.stack) m.classList.add('dragging');
    node.setPointerCapture(ev.pointerId);
    ev.preventDefault();
  };
  node.onpointermove = (ev) => {
    if (!drag) return;
    const p = svgPoint(node, ev.clientX, ev.clientY);
    drag.dx = p.x - drag.start.x;
    drag.dy = p.y - drag.start.y;
    for (const m of drag.stack) m.setAttribute('transform', `translate(${drag.dx} ${drag.dy})`);
  };
  const end = (ev) => {
    if (!drag) return;
    const d = drag;
    drag = null;
    if (node.hasPointerCapture(ev.pointerId)) node.releasePointerCapture(ev.pointerId);
    for (const m of d.stack) m.classList.remove('dragging');
    if (Math.hypot(d.dx, d.dy) >= 0.002) onMove(d.id, d.dx, -d.dy);
    else for (const m of d.stack) m.removeAttribute('transform');
  };
  node.onpointerup = end;
  node.onpointercancel = end;
}

/** Returns a copy of `scene` with `id` and its stack moved by (dx, dy) metres in T. */
export function moveInScene(scene, id, dx, dy) {
  const copy = structuredClone(scene);
  const ids = stackOf(copy.objects, id);
  for (const o of copy.objects) {
    if (!ids.has(o.id)) continue;
    o.pose.x = Math.round((o.pose.x + dx) * 1e4) / 1e4;
    o.pose.y = Math.round((o.pose.y + dy) * 1e4) / 1e4;
  }
  return copy;
}
