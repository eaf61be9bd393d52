// The Table view: pick or load a task, see the observation and its scene graph, run a reasoner,
// step through the episode's moves, check the goal, drag objects on the top view, export.
import { api, startJob, cancelJob, download } from './api.js';
import { el, svg, fill, field, select, setOptions, errorBox, num, pt, readFileText, reasonerControls, badge } from './ui.js';
import { drawTopView, moveInScene, categoryColour } from './topview.js';

const PLAY_INTERVAL_MS = 800;

/** A step record whose result is a failed check: anything but "ok..." or "done...". */
export function isFailedStep(step) {
  const r = String(step.result ?? '');
  return !(r.startsWith('ok') || r.startsWith('done'));
}

export function createTableView(root, info) {
  const s = {
    task: null, // the task JSON the next run uses (the scene possibly edited on the top view)
    edited: false,
    observation: null, // the /api/table/observe answer of the task's scene
    job: null,
    stream: null,
    state: 'idle', // idle | starting | running | done | cancelled | failed
    start: null,
    steps: [],
    done: null,
    cursor: -1, // -1: the first observation; k: the k-th step record
    follow: true,
    timer: null,
  };
  const error = errorBox('table-error');

  // ---- task source -------------------------------------------------------------------------
  const families = info.families || [];
  const level = select('table-level', [1, 2, 3, 4].map((l) => ({ value: l, label: `level ${l}` })), 2);
  const family = select('table-family', []);
  const seed = el('input', { type: 'number', min: 0, step: 1, value: 3, testid: 'table-seed' });
  const updateFamilies = () => {
    const l = Number(level.value);
    const names = families.filter((f) => !f.levels || f.levels.includes(l)).map((f) => f.family);
    setOptions(family, [{ value: '', label: 'any (drawn by the seed)' }, ...names], family.value);
  };
  level.addEventListener('change', updateFamilies);
  updateFamilies();
  const generateBtn = el('button', { testid: 'table-generate', class: 'primary', text: 'Load task',
                                     onclick: () => loadTask(generateRequest()) });
  const generateRequest = () => {
    const req = { level: Number(level.value), seed: Number(seed.value) };
    if (family.value) req.family = family.value;
    return req;
  };

  const fileSel = select('table-file', [{ value: '', label: '(press ↻ to list the task files)' }]);
  const refreshFiles = async () => {
    try {
      const r = await api('/api/files?ext=.json');
      setOptions(fileSel, r.files.length ? r.files.map((f) => ({ value: f.path, label: `${f.path} (${f.bytes} B)` }))
                                         : [{ value: '', label: '(no .json file in the data folders)' }]);
    } catch (e) {
      error.show(e);
    }
  };
  const fileBtn = el('button', { testid: 'table-load-file', text: 'Load file',
                                 onclick: () => fileSel.value && loadTask({ path: fileSel.value }) });

  const pasted = el('textarea', { testid: 'table-task-json', rows: 5, placeholder: 'paste a task JSON (docs/tasks.md)' });
  const upload = el('input', { type: 'file', accept: '.json,application/json', testid: 'table-task-upload' });
  upload.addEventListener('change', async () => {
    if (upload.files[0]) pasted.value = await readFileText(upload.files[0]);
  });
  const useJsonBtn = el('button', { testid: 'table-use-json', text: 'Use JSON', onclick: () => usePasted() });

  const sourceTabs = el('div', { class: 'seg' });
  const panes = {
    generate: el('div', { class: 'pane' }, field('level', level), field('family', family), field('seed', seed), generateBtn),
    file: el('div', { class: 'pane', hidden: true },
             el('div', { class: 'row' }, fileSel, el('button', { title: 'list the files', text: '↻', onclick: refreshFiles })),
             fileBtn),
    json: el('div', { class: 'pane', hidden: true }, pasted, upload, useJsonBtn),
  };
  for (const [name, label] of [['generate', 'Generate'], ['file', 'File'], ['json', 'JSON']]) {
    sourceTabs.append(el('button', {
      testid: `table-source-${name}`, class: name === 'generate' ? 'on' : '', text: label,
      onclick: (ev) => {
        for (const b of sourceTabs.children) b.classList.toggle('on', b === ev.currentTarget);
        for (const [n, p] of Object.entries(panes)) p.hidden = n !== name;
        if (name === 'file' && fileSel.options.length <= 1 && !fileSel.value) refreshFiles();
      },
    }));
  }

  // ---- run options -------------------------------------------------------------------------
  const taskInfo = el('div', { class: 'task-info', testid: 'table-task-info', text: 'no task loaded' });
  const instruction = el('textarea', { testid: 'table-instruction', rows: 3, placeholder: 'the instruction' });
  const reasoner = reasonerControls('table', info.reasoners || ['heuristic']);
  const noise = el('input', { type: 'number', min: 0, max: 1, step: 0.05, value: 0, testid: 'table-noise' });
  const rationale = el('input', { type: 'checkbox', checked: true, testid: 'table-rationale' });
  const refine = el('input', { type: 'checkbox', checked: true, testid: 'table-refine' });
  const perception = select('table-perception', info.perceptions || ['labels', 'geometric'], 'labels');
  perception.addEventListener('change', () => s.task && observe());
  const runBtn = el('button', { testid: 'table-run', class: 'primary', text: 'Run', disabled: true, onclick: () => run() });
  const cancelBtn = el('button', { testid: 'table-cancel', text: 'Cancel', disabled: true, onclick: () => cancel() });
  const stateBadge = badge('idle', null, 'table-state');
  const jobLabel = el('span', { class: 'hint job', testid: 'table-job' });
  const exportScene = el('button', { testid: 'table-export-scene', text: 'scene JSON', disabled: true, onclick: () => exportSceneJson() });
  const exportTask = el('button', { testid: 'table-export-task', text: 'task JSON', disabled: true,
                                    onclick: () => download(`${s.task.id || 'task'}.json`, s.task) });
  const exportEpisode = el('button', { testid: 'table-export-episode', text: 'episode log', disabled: true,
                                       onclick: () => download(`${s.task.id || 'task'}-episode.json`, s.done.episode) });

  const controls = el('aside', { class: 'controls' },
    el('h2', { text: 'Task' }), sourceTabs, ...Object.values(panes), taskInfo,
    el('h2', { text: 'Instruction' }), instruction,
    el('h2', { text: 'Reasoner' }), reasoner.node,
    field('noise σ', noise, '0 = none; perturbs the proposed points'),
    el('div', { class: 'row' }, el('label', { class: 'check' }, rationale, 'rationale'),
       el('label', { class: 'check' }, refine, 'refine')),
    field('perception', perception),
    el('div', { class: 'row buttons' }, runBtn, cancelBtn, stateBadge, jobLabel),
    el('h2', { text: 'Export' }), el('div', { class: 'row buttons' }, exportScene, exportTask, exportEpisode));

  // ---- main area ---------------------------------------------------------------------------
  const obsImg = el('img', { testid: 'table-image', alt: 'observation' });
  const overlay = svg('svg', { class: 'overlay', 'data-testid': 'table-overlay' });
  const overlayToggle = el('input', { type: 'checkbox', checked: true, testid: 'table-overlay-toggle' });
  overlayToggle.addEventListener('change', () => render());
  const frameLabel = el('span', { class: 'frame-label', testid: 'table-frame-label' });
  const topview = svg('svg', { class: 'topview', 'data-testid': 'table-topview' });
  const topHint = el('div', { class: 'hint', testid: 'table-topview-hint' });

  const firstBtn = el('button', { testid: 'table-first', title: 'first observation', text: '« first', onclick: () => goto(-1) });
  const backBtn = el('button', { testid: 'table-back', title: 'back one step (←)', text: '◀ back', onclick: () => goto(s.cursor - 1) });
  const playBtn = el('button', { testid: 'table-play', title: 'play the moves', text: '▶ play', onclick: () => togglePlay() });
  const stepBtn = el('button', { testid: 'table-step', title: 'one step on (→)', text: 'step ▶', onclick: () => goto(s.cursor + 1) });
  const lastBtn = el('button', { testid: 'table-last', title: 'last step', text: 'last »', onclick: () => goto(s.steps.length - 1) });
  const pos = el('span', { class: 'pos', testid: 'table-step-pos', text: '–' });
  const player = el('div', { class: 'player' }, firstBtn, backBtn, playBtn, stepBtn, lastBtn, pos);

  const stepDetail = el('div', { class: 'step-detail', testid: 'table-step-detail' });
  const stepList = el('ol', { class: 'step-list', testid: 'table-step-list', start: 0 });
  const goal = el('div', { class: 'goal', testid: 'table-goal' }, el('p', { class: 'hint', text: 'the goal is checked when the episode ends' }));
  const graphObjects = el('tbody', { testid: 'table-objects' });
  const graphRelations = el('ul', { class: 'relations', testid: 'table-relations' });

  const mainArea = el('div', { class: 'main' },
    error.node,
    el('div', { class: 'views2' },
      el('div', { class: 'card' },
        el('div', { class: 'card-head' }, el('h3', { text: 'Observation' }), frameLabel,
           el('label', { class: 'check' }, overlayToggle, 'scene graph')),
        el('div', { class: 'imgwrap' }, obsImg, overlay)),
      el('div', { class: 'card' },
        el('div', { class: 'card-head' }, el('h3', { text: 'Top view (table frame T)' })),
        topview, topHint)),
    el('div', { class: 'card' }, player,
      el('div', { class: 'steps2' }, stepDetail, el('div', {}, el('h3', { text: 'Step records' }), stepList))),
    el('div', { class: 'views2' },
      el('div', { class: 'card' }, el('h3', { text: 'Goal check' }), goal),
      el('div', { class: 'card' }, el('h3', { text: 'Scene graph (perceived)' }),
        el('table', { class: 'objects' },
          el('thead', {}, el('tr', {}, ...['id', 'category', 'point', 'on', 'height'].map((h) => el('th', { text: h })))),
          graphObjects),
        el('h4', { text: 'Relations' }), graphRelations)));

  root.append(controls, mainArea);

  // ---- actions -----------------------------------------------------------------------------
  async function loadTask(req) {
    error.clear();
    try {
      const r = await api('/api/table/task', req);
      setTask(r.task, false);
    } catch (e) {
      error.show(e);
    }
  }

  function usePasted() {
    error.clear();
    let task;
    try {
      task = JSON.parse(pasted.value);
    } catch (e) {
      error.show(new Error(`the pasted text is not JSON: ${e.message}`));
      return;
    }
    if (task && task.task && task.task.scene) task = task.task; // an answer of /api/table/task
    if (!task || typeof task !== 'object' || !task.scene) {
      error.show(new Error('the pasted JSON is not a task (docs/tasks.md: id, level, instruction, scene, goal, ...)'));
      return;
    }
    setTask(task, false);
  }

  function setTask(task, edited) {
    // A run of the task shown so far is abandoned: stop it on the server too.
    if (s.job && s.state === 'running') cancelJob(s.job).catch(() => {});
    stopStream();
    s.task = task;
    s.edited = edited;
    if (!edited) instruction.value = task.instruction || '';
    resetRun();
    const n = task.scene && task.scene.objects ? task.scene.objects.length : 0;
    fill(taskInfo,
      el('strong', { testid: 'table-task-id', text: task.id || '(no id)' }),
      ` · level ${task.level ?? '?'} · ${task.family ?? '?'} · ${n} objects · step limit ${task.step_limit ?? '?'}`,
      edited ? badge('scene edited', null, 'table-edited') : null);
    runBtn.disabled = false;
    exportTask.disabled = false;
    exportScene.disabled = false;
    observe();
  }

  async function observe() {
    const task = s.task;
    try {
      const r = await api('/api/table/observe', { task, perception: perception.value });
      if (task !== s.task) return;
      s.observation = r;
    } catch (e) {
      if (task !== s.task) return;
      s.observation = null;
      error.show(e);
    }
    render();
  }

  function resetRun() {
    stopPlay();
    s.job = null;
    s.start = null;
    s.steps = [];
    s.done = null;
    s.cursor = -1;
    s.follow = true;
    setState('idle');
  }

  function setState(state) {
    s.state = state;
    stateBadge.textContent = state;
    stateBadge.className = `badge ${state === 'done' ? 'good' : state === 'failed' ? 'bad' : ''}`;
    jobLabel.textContent = s.job ? `job ${s.job}` : '';
    const active = state === 'starting' || state === 'running';
    runBtn.disabled = !s.task || active;
    cancelBtn.disabled = !(state === 'running' && s.job);
    exportEpisode.disabled = !(s.done && s.done.episode);
  }

  async function run() {
    if (!s.task) return;
    error.clear();
    stopStream();
    resetRun();
    setState('starting');
    render();
    const body = {
      task: s.task,
      reasoner: reasoner.value(),
      noise: Number(noise.value) || 0,
      rationale: rationale.checked,
      refine: refine.checked,
      perception: perception.value,
    };
    const text = instruction.value.trim();
    if (text && text !== s.task.instruction) body.instruction = text;
    try {
      const r = await startJob('/api/table/run', body, onEvent, (msg) => {
        setState('failed');
        error.show(new Error(msg));
      });
      s.job = r.id;
      s.stream = r.stream;
      setState('running');
    } catch (e) {
      setState('idle');
      error.show(e);
    }
  }

  async function cancel() {
    if (!s.job) return;
    try {
      await cancelJob(s.job);
    } catch (e) {
      error.show(e);
    }
  }

  function stopStream() {
    if (s.stream) s.stream.close();
    s.stream = null;
  }

  function onEvent(name, data) {
    if (name === 'start') {
      s.start = data;
      s.steps = [];
      s.cursor = -1;
    } else if (name === 'step') {
      s.steps.push(data);
      if (s.follow && !s.timer) s.cursor = s.steps.length - 1;
    } else if (name === 'done') {
      s.done = data;
      setState('done');
    } else if (name === 'cancelled') {
      s.done = null;
      setState('cancelled');
    } else if (name === 'failed') {
      setState('failed');
      error.show(data.error ? { status: 0, ...data.error } : new Error('the job failed'));
    }
    render();
  }

  function goto(k) {
    s.follow = false;
    s.cursor = Math.max(-1, Math.min(s.steps.length - 1, k));
    render();
  }

  function togglePlay() {
    if (s.timer) {
      stopPlay();
      render();
      return;
    }
    s.follow = false;
    if (s.cursor >= s.steps.length - 1) s.cursor = -1;
    s.timer = setInterval(() => {
      if (s.cursor < s.steps.length - 1) {
        s.cursor += 1;
      } else if (s.state !== 'running' && s.state !== 'starting') {
        stopPlay();
      }
      render();
    }, PLAY_INTERVAL_MS);
    render();
  }

  function stopPlay() {
    if (s.timer) clearInterval(s.timer);
    s.timer = null;
  }

  function shownScene() {
    if (s.cursor >= 0 && s.steps[s.cursor] && s.steps[s.cursor].scene) return s.steps[s.cursor].scene;
    return s.task ? s.task.scene : null;
  }

  function exportSceneJson() {
    const scene = shownScene();
    const suffix = s.cursor >= 0 ? `-scene-step${s.cursor}` : '-scene';
    download(`${(s.task && s.task.id) || 'task'}${suffix}.json`, scene);
  }

  function onDrag(id, dx, dy) {
    const task = structuredClone(s.task);
    task.scene = moveInScene(task.scene, id, dx, dy);
    setTask(task, true);
  }

  // ---- rendering ---------------------------------------------------------------------------
  function render() {
    renderObservation();
    renderTopView();
    renderPlayer();
    renderStepDetail();
    renderStepList();
    renderGoal();
    renderGraph();
  }

  /** The image of record k, or (a record without one, e.g. "done") the latest before it. */
  function imageFor(k) {
    for (let j = k; j >= 0; j--) if (s.steps[j] && s.steps[j].image) return { src: s.steps[j].image, from: j };
    const first = s.observation ? s.observation.image : s.start ? s.start.image : '';
    return { src: first, from: -1 };
  }

  /**
   * The refined target layout record k executes: its own plan, or that of the earlier record of
   * the same answer (one answer whose plan has several moves gives one record per move).
   */
  function planFor(k) {
    const st = s.steps[k];
    if (!st) return null;
    for (let j = k; j >= 0 && s.steps[j].step === st.step; j--) {
      if (s.steps[j].plan && s.steps[j].plan.length) return { plan: s.steps[j].plan, from: j };
    }
    return null;
  }

  /** The rationale behind record k: its own, or that of the earlier record of the same answer. */
  function thoughtFor(k) {
    const st = s.steps[k];
    for (let j = k; j >= 0 && s.steps[j].step === st.step; j--) {
      if (s.steps[j].thought) return { text: s.steps[j].thought, from: j };
    }
    return { text: '', from: k };
  }

  function renderObservation() {
    const step = s.cursor >= 0 ? s.steps[s.cursor] : null;
    const { src, from } = imageFor(s.cursor);
    if (src && obsImg.getAttribute('src') !== src) obsImg.src = src;
    if (!src) obsImg.removeAttribute('src');
    frameLabel.textContent = !step ? (s.observation ? 'first observation' : '')
      : from === s.cursor ? `step record ${s.cursor} (red: proposed, green: executed)`
      : `record ${s.cursor} has no image; showing ${from >= 0 ? 'record ' + from : 'the first observation'}`;
    overlay.replaceChildren();
    const obs = s.observation;
    overlay.style.display = !step && obs && overlayToggle.checked ? '' : 'none';
    if (!obs || step) return;
    const W = obs.width || obsImg.naturalWidth || 1;
    const H = obs.height || obsImg.naturalHeight || 1;
    overlay.setAttribute('viewBox', `0 0 ${W} ${H}`);
    overlay.setAttribute('preserveAspectRatio', 'none');
    if (obs.table && obs.table.length)
      overlay.append(svg('polygon', { class: 'support', points: obs.table.map(([x, y]) => `${x * W},${y * H}`).join(' ') }));
    for (const o of obs.objects || []) {
      const colour = categoryColour(o.category);
      const g = svg('g', { class: 'sg-object', 'data-testid': `overlay-object-${o.id}` });
      if (o.box) {
        const [x0, y0, x1, y1] = o.box;
        g.append(svg('rect', { x: x0 * W, y: y0 * H, width: (x1 - x0) * W, height: (y1 - y0) * H, stroke: colour }));
      }
      if (o.point) {
        g.append(svg('circle', { cx: o.point[0] * W, cy: o.point[1] * H, r: 4, fill: colour }));
        g.append(svg('text', { x: o.point[0] * W + 6, y: o.point[1] * H - 6,
                               text: `${o.id} ${o.category}${o.on ? ' on ' + o.on : ''}` }));
      }
      g.append(svg('title', { text: `${o.id}: ${o.category} at ${pt(o.point)}${o.on ? ', on ' + o.on : ''}` }));
      overlay.append(g);
    }
  }

  function renderTopView() {
    const step = s.cursor >= 0 ? s.steps[s.cursor] : null;
    const scene = shownScene();
    const draggable = !step && !!s.task && s.state !== 'running' && s.state !== 'starting';
    const plan = step ? planFor(s.cursor) : null;
    drawTopView(topview, scene, { plan: plan ? plan.plan : null, draggable, onMove: onDrag });
    topHint.textContent = !scene ? 'load a task to see its scene'
      : step ? (plan
        ? `the world after step record ${s.cursor}; dashed: the refined target layout of step ${step.step}'s answer (${plan.plan.length} object(s))`
        : `the world after step record ${s.cursor}`)
      : draggable ? 'drag an object standing on the table (with what stands on it) to a new pose, then Run again'
      : 'the world at the start';
  }

  function renderPlayer() {
    const n = s.steps.length;
    pos.textContent = n === 0 ? (s.state === 'running' ? 'waiting for the first step…' : 'no steps yet')
      : s.cursor < 0 ? `start · ${n} step record(s)` : `step record ${s.cursor + 1} of ${n}`;
    firstBtn.disabled = backBtn.disabled = s.cursor < 0;
    stepBtn.disabled = lastBtn.disabled = s.cursor >= n - 1;
    playBtn.disabled = n === 0;
    playBtn.textContent = s.timer ? '❚❚ pause' : '▶ play';
  }

  function renderStepDetail() {
    const step = s.cursor >= 0 ? s.steps[s.cursor] : null;
    if (!step) {
      fill(stepDetail, el('p', { class: 'hint', text: s.steps.length ? 'press step ▶ to see the first step record'
                                                                      : 'run a reasoner to see its steps' }));
      return;
    }
    const failed = isFailedStep(step);
    const thought = thoughtFor(s.cursor);
    const move = (m) => (m ? `${pt(m.start)} → ${pt(m.end)}` : '–');
    fill(stepDetail,
      el('div', { class: 'row' },
        el('strong', { text: `record ${step.index ?? s.cursor} · step ${step.step}` }),
        step.collision ? badge('collision', false, 'table-step-collision') : null,
        failed ? badge('failed check', false, 'table-step-failed') : badge('ok', true)),
      el('h4', { testid: 'table-thought-head', text: thought.from === s.cursor ? 'Thought' : `Thought (of record ${thought.from}'s answer, which this record continues)` }),
      el('p', { class: 'thought', testid: 'table-thought', text: thought.text || '(no rationale)' }),
      el('dl', {},
        el('dt', { text: 'action' }), el('dd', { testid: 'table-action', text: step.parsed_action ?? '–' }),
        el('dt', { text: 'proposed' }), el('dd', { class: 'proposed', testid: 'table-proposed', text: move(step.proposed) }),
        el('dt', { text: 'executed' }), el('dd', { class: 'executed', testid: 'table-executed', text: move(step.executed) }),
        el('dt', { text: 'refinement' }), el('dd', { testid: 'table-refinement', text: step.refinement || '–' }),
        el('dt', { text: 'result' }), el('dd', { class: failed ? 'bad' : '', testid: 'table-result', text: step.result ?? '–' }),
        el('dt', { text: 'target layout' }),
        el('dd', { testid: 'table-plan', text: step.plan && step.plan.length
          ? step.plan.map((m) => `${m.object} → (${num(m.to[0], 3)}, ${num(m.to[1], 3)})`).join('; ') : '–' })),
      el('details', {}, el('summary', { text: 'raw answer' }), el('pre', { testid: 'table-raw-answer', text: step.raw_answer ?? '' })),
      el('details', {}, el('summary', { text: `prompt (${step.prompt_id ?? ''})` }), el('pre', { text: step.prompt ?? '' })));
  }

  function renderStepList() {
    stepList.replaceChildren(...s.steps.map((st, k) => {
      const failed = isFailedStep(st);
      return el('li', {
        testid: 'table-step-row', class: `${k === s.cursor ? 'current' : ''} ${failed ? 'bad' : ''} ${st.collision ? 'collision' : ''}`,
        title: st.result ?? '', onclick: () => goto(k),
      }, `${st.parsed_action ?? '?'} → ${st.result ?? '?'}`, st.collision ? ' · collision' : '');
    }));
  }

  function renderGoal() {
    const d = s.done;
    if (!d) {
      const text = s.state === 'cancelled' ? 'the episode was cancelled'
        : s.state === 'failed' ? 'the episode failed'
        : s.state === 'running' ? 'running…' : 'the goal is checked when the episode ends';
      fill(goal, el('p', { class: 'hint', testid: 'table-goal-status', text }));
      return;
    }
    fill(goal,
      el('div', { class: 'row' },
        badge(d.success ? 'success' : 'not reached', !!d.success, 'table-success'),
        badge(d.said_done ? 'said done' : 'did not say done', d.said_done ? true : null, 'table-said-done'),
        d.collided ? badge('collided', false, 'table-collided') : null),
      el('dl', {},
        el('dt', { text: 'moves' }), el('dd', { testid: 'table-moves', text: d.moves }),
        el('dt', { text: 'steps' }), el('dd', { testid: 'table-steps', text: d.steps }),
        el('dt', { text: 'invalid actions' }), el('dd', { text: d.invalid_actions }),
        el('dt', { text: 'reasoner errors' }), el('dd', { text: d.reasoner_errors }),
        el('dt', { text: 'message' }), el('dd', { testid: 'table-message', text: d.message })),
      el('pre', { class: 'goal-text', testid: 'table-goal-text', text: d.goal ?? '' }));
  }

  function renderGraph() {
    const obs = s.observation;
    graphObjects.replaceChildren(...((obs && obs.objects) || []).map((o) =>
      el('tr', { testid: 'table-object-row' }, el('td', { text: o.id }), el('td', { text: o.category }),
         el('td', { text: pt(o.point) }), el('td', { text: o.on ?? 'table' }), el('td', { text: num(o.height_m, 3) }))));
    // One line per subject: "o0: right_of o1 · behind o2 · ...".
    const bySubject = new Map();
    for (const r of (obs && obs.relations) || []) {
      if (!bySubject.has(r.subject)) bySubject.set(r.subject, []);
      bySubject.get(r.subject).push(r);
    }
    graphRelations.replaceChildren(...[...bySubject].map(([subject, rs]) =>
      el('li', {}, el('strong', { text: `${subject}: ` }),
         ...rs.map((r, i) => [i ? ' · ' : '', el('span', { testid: 'table-relation', text: `${r.relation} ${r.reference}` })]))));
    if (obs && !(obs.relations || []).length) graphRelations.append(el('li', { class: 'hint', text: 'no relation' }));
  }

  render();
  return {
    name: 'table',
    onKey(ev) {
      if (ev.target.closest('input, textarea, select')) return;
      if (ev.key === 'ArrowLeft') goto(s.cursor - 1);
      else if (ev.key === 'ArrowRight') goto(s.cursor + 1);
    },
  };
}
