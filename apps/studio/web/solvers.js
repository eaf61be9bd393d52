// The Solvers view: paste, upload or generate a placement problem (docs/solvers.md), refine it with
// one of the solvers, see the region, the current / candidate / refined poses and the violated
// terms before and after. Switching the solver refines again.
import { api } from './api.js';
import { el, svg, fill, field, select, errorBox, num, readFileText, footprintPolygon, badge } from './ui.js';

const MARGIN_M = 0.05;

/** A problem as JSON that reads well in the textarea: one line per object and per constraint. */
export function compactJson(p) {
  const lines = Object.entries(p).map(([k, v]) =>
    Array.isArray(v) && v.length && v[0] && typeof v[0] === 'object' && !Array.isArray(v[0])
      ? `  ${JSON.stringify(k)}: [\n${v.map((x) => '    ' + JSON.stringify(x)).join(',\n')}\n  ]`
      : `  ${JSON.stringify(k)}: ${JSON.stringify(v)}`);
  return `{\n${lines.join(',\n')}\n}\n`;
}

export function createSolversView(root, info) {
  const s = { problem: null, answer: null, busy: false };
  const error = errorBox('solvers-error');

  const text = el('textarea', { testid: 'solvers-problem', rows: 14, spellcheck: 'false', wrap: 'off',
                                placeholder: '{"region": [[x, y], ...], "objects": [...], "constraints": [...]}' });
  const upload = el('input', { type: 'file', accept: '.json,application/json', testid: 'solvers-upload' });
  upload.addEventListener('change', async () => {
    if (!upload.files[0]) return;
    text.value = await readFileText(upload.files[0]);
    parseProblem();
  });
  text.addEventListener('change', () => parseProblem());
  const exSeed = el('input', { type: 'number', min: 0, value: 3, testid: 'solvers-example-seed' });
  const exObjects = el('input', { type: 'number', min: 1, max: 60, value: 8, testid: 'solvers-example-objects' });
  const exBtn = el('button', { testid: 'solvers-example', text: 'Generate example', onclick: () => example() });
  const solver = select('solvers-solver', info.solvers || ['auto', 'fast', 'ceres', 'ipopt'], 'auto');
  solver.addEventListener('change', () => s.answer && refine());
  const seed = el('input', { type: 'number', min: 0, value: 1, testid: 'solvers-seed' });
  const refineBtn = el('button', { testid: 'solvers-refine', class: 'primary', text: 'Refine', onclick: () => refine() });

  const controls = el('aside', { class: 'controls' },
    el('h2', { text: 'Placement problem' }), text, upload,
    el('div', { class: 'row' }, field('seed', exSeed), field('objects', exObjects)), exBtn,
    el('h2', { text: 'Solver' }), field('solver', solver), field('restart seed', seed),
    el('div', { class: 'row buttons' }, refineBtn));

  const drawing = svg('svg', { class: 'topview', 'data-testid': 'solvers-svg' });
  const legend = el('div', { class: 'legend' },
    el('span', { class: 'lg current', text: 'current pose' }), el('span', { class: 'lg candidate', text: 'candidate (proposal)' }),
    el('span', { class: 'lg refined', text: 'refined' }), el('span', { class: 'lg fixed', text: 'fixed' }));
  const summary = el('div', { class: 'goal', testid: 'solvers-summary' });
  const before = el('ul', { class: 'violations', testid: 'solvers-before' });
  const after = el('ul', { class: 'violations', testid: 'solvers-after' });
  const poses = el('tbody', { testid: 'solvers-poses' });
  const constraints = el('ul', { class: 'relations', testid: 'solvers-constraints' });

  const mainArea = el('div', { class: 'main' },
    error.node,
    el('div', { class: 'views2' },
      el('div', { class: 'card' }, el('h3', { text: 'Region and poses' }), drawing, legend),
      el('div', { class: 'card' }, el('h3', { text: 'Result' }), summary,
         el('h4', { text: 'Violated terms before (at the candidates)' }), before,
         el('h4', { text: 'Violated terms after' }), after)),
    el('div', { class: 'views2' },
      el('div', { class: 'card' }, el('h3', { text: 'Solution' }),
         el('table', { class: 'objects' },
           el('thead', {}, el('tr', {}, ...['id', 'x', 'y', 'yaw', 'moved from candidate'].map((h) => el('th', { text: h })))),
           poses)),
      el('div', { class: 'card' }, el('h3', { text: 'Constraints' }), constraints)));
  root.append(controls, mainArea);

  function parseProblem() {
    error.clear();
    if (!text.value.trim()) {
      s.problem = null;
      render();
      return null;
    }
    try {
      let p = JSON.parse(text.value);
      if (p && p.problem && p.problem.objects) p = p.problem; // an answer of /api/solvers/example
      s.problem = p;
    } catch (e) {
      s.problem = null;
      error.show(new Error(`the problem is not JSON: ${e.message}`));
    }
    s.answer = null;
    render();
    return s.problem;
  }

  async function example() {
    error.clear();
    try {
      const r = await api('/api/solvers/example', { seed: Number(exSeed.value), objects: Number(exObjects.value) });
      text.value = compactJson(r.problem);
      s.problem = r.problem;
      s.answer = null;
      render();
    } catch (e) {
      error.show(e);
    }
  }

  async function refine() {
    const problem = parseProblem();
    if (!problem || s.busy) return;
    s.busy = true;
    refineBtn.disabled = true;
    fill(summary, el('p', { class: 'hint', testid: 'solvers-status', text: `refining with ${solver.value}…` }));
    try {
      s.answer = await api('/api/solvers/refine', { problem, solver: solver.value, seed: Number(seed.value) });
    } catch (e) {
      s.answer = null;
      error.show(e);
    }
    s.busy = false;
    refineBtn.disabled = false;
    render();
  }

  // ---- rendering ---------------------------------------------------------------------------
  function render() {
    renderDrawing();
    renderResult();
  }

  const toSvg = ([x, y]) => [x, -y];
  const pts = (poly) => poly.map((p) => toSvg(p).map((v) => v.toFixed(4)).join(',')).join(' ');
  const asScene = (o, pose) => ({ shape: o.shape, size_m: o.size_m, pose: { x: pose.x, y: pose.y, yaw: pose.yaw_rad ?? pose.yaw ?? 0 } });

  function shape(o, pose, cls) {
    const f = asScene(o, pose);
    return o.shape === 'cylinder'
      ? svg('circle', { class: cls, cx: f.pose.x, cy: -f.pose.y, r: o.size_m[0] / 2 })
      : svg('polygon', { class: cls, points: pts(footprintPolygon(f)) });
  }

  function renderDrawing() {
    drawing.replaceChildren();
    const p = s.problem;
    if (!p || !Array.isArray(p.region) || !p.region.length) return;
    const xs = p.region.map((q) => q[0]);
    const ys = p.region.map((q) => q[1]);
    const x0 = Math.min(...xs) - MARGIN_M;
    const x1 = Math.max(...xs) + MARGIN_M;
    const y0 = Math.min(...ys) - MARGIN_M;
    const y1 = Math.max(...ys) + MARGIN_M;
    drawing.setAttribute('viewBox', `${x0} ${-y1} ${x1 - x0} ${y1 - y0}`);
    drawing.append(svg('defs', {}, svg('marker', { id: 'sv-arrowhead', viewBox: '0 0 10 10', refX: 9, refY: 5, markerWidth: 5,
                                                  markerHeight: 5, orient: 'auto-start-reverse' },
                                       svg('path', { d: 'M0,0 L10,5 L0,10 z', class: 'arrowhead' }))));
    drawing.append(svg('polygon', { class: 'table-top', points: pts(p.region), 'data-testid': 'solvers-region' }));
    const refined = new Map(((s.answer && s.answer.solution && s.answer.solution.poses) || []).map((q) => [q.id, q]));
    for (const o of p.objects || []) {
      if (!o.current_pose || !o.size_m) continue;
      const movable = o.movable !== false;
      const cand = o.candidate_pose || o.current_pose;
      const g = svg('g', { class: 'sv-object', 'data-testid': `solvers-object-${o.id}` });
      if (!movable) {
        g.append(shape(o, o.current_pose, 'fixed'));
      } else {
        g.append(shape(o, o.current_pose, 'current'), shape(o, cand, 'candidate'));
        const r = refined.get(o.id);
        if (r) {
          g.append(shape(o, r, 'refined'));
          if (Math.hypot(r.x - cand.x, r.y - cand.y) > 1e-3)
            g.append(svg('line', { class: 'plan-arrow', x1: cand.x, y1: -cand.y, x2: r.x, y2: -r.y, 'marker-end': 'url(#sv-arrowhead)' }));
        }
      }
      const at = refined.get(o.id) || (movable ? cand : o.current_pose);
      g.append(svg('text', { class: 'object-label', x: at.x, y: -at.y, 'text-anchor': 'middle', 'dominant-baseline': 'middle', text: o.id }),
               svg('title', { text: `${o.id} (${o.shape}${movable ? '' : ', fixed'})` }));
      drawing.append(g);
    }
  }

  function violationText(v) {
    if (typeof v === 'string') return v;
    if (v && typeof v.text === 'string') return v.text;
    if (v && typeof v === 'object') {
      const who = [v.a ?? v.subject ?? v.object, v.b ?? v.reference].filter((x) => x !== undefined && x !== null).join(' / ');
      const kind = v.kind ?? v.term ?? v.relation ?? '';
      const amount = v.amount_m ?? v.violation_m ?? v.value ?? v.amount;
      if (kind || who) return `${kind}${who ? ' ' + who : ''}${amount !== undefined ? `: ${num(amount, 4)} m` : ''}`;
    }
    return JSON.stringify(v);
  }

  function constraintText(c) {
    const bounds = [['min_m', 'min'], ['max_m', 'max'], ['margin_m', 'margin'], ['tolerance_m', 'tolerance']]
      .filter(([k]) => typeof c[k] === 'number' && !(k === 'min_m' && c[k] === 0))
      .map(([k, name]) => `${name} ${num(c[k], 3)} m`);
    return `${(c.subjects || []).join(', ')} ${c.relation}${c.reference ? ' ' + c.reference : ''}` +
      (bounds.length ? ` (${bounds.join(', ')})` : '');
  }

  function listViolations(node, part) {
    const vs = (part && part.violations) || [];
    node.replaceChildren(...(vs.length ? vs.map((v) => el('li', { testid: 'solvers-violation', text: violationText(v) }))
                                        : [el('li', { class: 'none', testid: 'solvers-no-violation', text: part ? 'none' : '–' })]));
  }

  function renderResult() {
    const a = s.answer;
    const p = s.problem;
    constraints.replaceChildren(...((p && p.constraints) || []).map((c) =>
      el('li', { testid: 'solvers-constraint', text: constraintText(c) })));
    if (p && !(p.constraints || []).length) constraints.append(el('li', { class: 'hint', text: 'none (non-collision and region only)' }));
    if (!a) {
      if (!s.busy) fill(summary, el('p', { class: 'hint', testid: 'solvers-status', text: p ? 'press Refine' : 'paste, upload or generate a problem' }));
      before.replaceChildren();
      after.replaceChildren();
      poses.replaceChildren();
      return;
    }
    const sm = a.summary || (a.solution && a.solution.summary) || {};
    fill(summary,
      el('div', { class: 'row' }, badge(a.feasible ? 'feasible' : 'infeasible', !!a.feasible, 'solvers-feasible'),
         sm.solver_used ? badge(`solver: ${sm.solver_used}`, null, 'solvers-solver-used') : null),
      el('dl', {},
        el('dt', { text: 'largest violation' }), el('dd', { testid: 'solvers-max-violation', text: sm.max_violation_m !== undefined ? `${num(sm.max_violation_m, 5)} m` : '–' }),
        el('dt', { text: 'iterations / restarts' }), el('dd', { text: `${sm.iterations ?? '–'} / ${sm.restarts ?? '–'}` }),
        el('dt', { text: 'time' }), el('dd', { text: sm.time_ms !== undefined ? `${num(sm.time_ms, 1)} ms` : '–' }),
        el('dt', { text: 'termination' }), el('dd', { text: sm.termination ?? '–' }),
        el('dt', { text: 'message' }), el('dd', { testid: 'solvers-message', text: a.message || sm.message || '–' })));
    listViolations(before, a.before);
    listViolations(after, a.after);
    poses.replaceChildren(...((a.solution && a.solution.poses) || []).map((q) =>
      el('tr', { testid: 'solvers-pose-row' }, el('td', { text: q.id }), el('td', { text: num(q.x, 4) }), el('td', { text: num(q.y, 4) }),
         el('td', { text: num(q.yaw_rad, 3) }), el('td', { text: q.moved_from_candidate_m !== undefined ? `${num(q.moved_from_candidate_m * 1000, 1)} mm` : '–' }))));
  }

  render();
  return { name: 'solvers' };
}
