// The House view: pick a house file, a house and an episode; watch the object-goal episode on the
// top-down map and in the egocentric view; step, play, pause, cancel, or click the view to give the
// subgoal yourself.
import { api, startJob, cancelJob, controlJob } from './api.js';
import { el, svg, fill, field, select, setOptions, errorBox, num, pt, reasonerControls, badge } from './ui.js';

export function createHouseView(root, info) {
  const s = {
    map: null, // {image, width, height, pixels_per_m, origin}
    episodes: [],
    job: null,
    stream: null,
    state: 'idle', // idle | starting | running | waiting | done | cancelled | failed
    startEv: null,
    view: null, // the latest `view` event
    steps: [],
    done: null,
    waiting: false,
    selected: -1, // -1 follows the latest step
    click: null, // the point last clicked on the view
  };
  const error = errorBox('house-error');

  // ---- choosing the episode ----------------------------------------------------------------
  const fileSel = select('house-file', [{ value: '', label: 'listing house files…' }]);
  const houseSel = select('house-index', [{ value: '', label: '(pick a house file)' }]);
  const epCount = el('input', { type: 'number', min: 1, max: 64, value: 8, testid: 'house-ep-count' });
  const epSeed = el('input', { type: 'number', min: 0, value: 1, testid: 'house-ep-seed' });
  const epLoad = el('button', { testid: 'house-ep-load', text: 'Draw episodes', disabled: true, onclick: () => loadEpisodes() });
  const epSel = select('house-episode', [{ value: '', label: '(draw episodes)' }]);
  const epInfo = el('div', { class: 'hint', testid: 'house-episode-info' });
  fileSel.addEventListener('change', () => loadHouses());
  houseSel.addEventListener('change', () => selectHouse());
  epSel.addEventListener('change', () => showEpisodeInfo());

  const reasoner = reasonerControls('house', info.reasoners || ['heuristic']);
  const noise = el('input', { type: 'number', min: 0, max: 1, step: 0.05, value: 0, testid: 'house-noise' });
  const rationale = el('input', { type: 'checkbox', checked: true, testid: 'house-rationale' });
  const mode = select('house-mode', [{ value: 'step', label: 'step by step' }, { value: 'play', label: 'play' }], 'step');

  const startBtn = el('button', { testid: 'house-start', class: 'primary', text: 'Start', disabled: true, onclick: () => start() });
  const stepBtn = el('button', { testid: 'house-step', text: 'Step', disabled: true, onclick: () => control({ action: 'step' }) });
  const playBtn = el('button', { testid: 'house-play', text: '▶ Play', disabled: true, onclick: () => control({ action: 'play' }) });
  const pauseBtn = el('button', { testid: 'house-pause', text: '❚❚ Pause', disabled: true, onclick: () => control({ action: 'pause' }) });
  const cancelBtn = el('button', { testid: 'house-cancel', text: 'Cancel', disabled: true, onclick: () => cancel() });
  const stateBadge = badge('idle', null, 'house-state');
  const jobLabel = el('span', { class: 'hint job', testid: 'house-job' });

  const controls = el('aside', { class: 'controls' },
    el('h2', { text: 'House' }), field('house file', fileSel), field('house', houseSel),
    el('h2', { text: 'Episode' }),
    el('div', { class: 'row' }, field('count', epCount), field('seed', epSeed)), epLoad,
    field('episode', epSel), epInfo,
    el('h2', { text: 'Reasoner' }), reasoner.node, field('noise σ', noise),
    el('label', { class: 'check' }, rationale, 'rationale'),
    field('mode', mode),
    el('div', { class: 'row buttons' }, startBtn, stateBadge, jobLabel),
    el('div', { class: 'row buttons' }, stepBtn, playBtn, pauseBtn, cancelBtn));

  // ---- main area ---------------------------------------------------------------------------
  const mapImg = el('img', { testid: 'house-map-img', alt: 'house map' });
  const mapOverlay = svg('svg', { class: 'overlay', 'data-testid': 'house-map-overlay' });
  const mapLegend = el('div', { class: 'legend' },
    el('span', { class: 'lg agent', text: 'agent' }), el('span', { class: 'lg traj', text: 'trajectory' }),
    el('span', { class: 'lg path', text: 'OMPL path' }), el('span', { class: 'lg frontier', text: 'frontiers' }),
    el('span', { class: 'lg seen', text: 'seen objects' }), el('span', { class: 'lg subgoal', text: 'subgoal' }));
  const viewImg = el('img', { testid: 'house-view-img', alt: 'egocentric view' });
  const clickMarker = el('div', { class: 'click-marker', hidden: true, testid: 'house-click-marker' });
  const viewWrap = el('div', { class: 'imgwrap clickable', testid: 'house-view' }, viewImg, clickMarker);
  const viewHint = el('div', { class: 'hint', testid: 'house-view-hint' });
  viewImg.addEventListener('click', (ev) => onViewClick(ev));
  const answer = el('div', { class: 'answer', testid: 'house-answer' });
  const stepList = el('ol', { class: 'step-list', testid: 'house-step-list', start: 0 });
  const doneBox = el('div', { class: 'goal', testid: 'house-done' });
  const title = el('div', { class: 'episode-title', testid: 'house-title' });

  const mainArea = el('div', { class: 'main' },
    error.node, title,
    el('div', { class: 'house-grid' },
      el('div', { class: 'card map-card' }, el('div', { class: 'card-head' }, el('h3', { text: 'Map (floor frame F, from above)' })),
         el('div', { class: 'imgwrap' }, mapImg, mapOverlay), mapLegend),
      el('div', { class: 'card' }, el('div', { class: 'card-head' }, el('h3', { text: 'Current view' })), viewWrap, viewHint),
      el('div', { class: 'card' }, el('h3', { text: 'Reasoning step' }), answer)),
    el('div', { class: 'views2' },
      el('div', { class: 'card' }, el('h3', { text: 'Steps' }), stepList),
      el('div', { class: 'card' }, el('h3', { text: 'Outcome' }), doneBox)));
  root.append(controls, mainArea);

  // ---- loading -----------------------------------------------------------------------------
  async function loadFiles() {
    try {
      const r = await api('/api/files?ext=.jsonl.gz');
      const files = r.files || [];
      setOptions(fileSel, files.length ? files.map((f) => ({ value: f.path, label: f.path.split('/').slice(-3).join('/') }))
                                       : [{ value: '', label: '(no .jsonl.gz house file in the data folders)' }]);
      if (files.length) await loadHouses();
    } catch (e) {
      error.show(e);
    }
  }

  async function loadHouses() {
    error.clear();
    if (!fileSel.value) return;
    try {
      const r = await api('/api/house/list', { path: fileSel.value });
      setOptions(houseSel, r.houses.map((h) => ({ value: h.index, label: `#${h.index} ${h.name ?? ''} · ${h.rooms} rooms · ${h.objects} objects` })));
      await selectHouse();
    } catch (e) {
      error.show(e);
    }
  }

  async function selectHouse() {
    error.clear();
    s.episodes = [];
    setOptions(epSel, [{ value: '', label: '(draw episodes)' }]);
    epLoad.disabled = houseSel.value === '';
    updateButtons();
    if (houseSel.value === '') return;
    try {
      const r = await api('/api/house/map', { path: fileSel.value, index: Number(houseSel.value) });
      if (!isActive()) {
        // A finished episode of another house gives way to this house's map.
        stop();
        Object.assign(s, { job: null, startEv: null, view: null, steps: [], done: null, waiting: false, selected: -1, click: null, map: r });
        setState('idle');
        render();
      }
    } catch (e) {
      error.show(e);
    }
  }

  async function loadEpisodes() {
    error.clear();
    try {
      const r = await api('/api/house/episodes', { path: fileSel.value, index: Number(houseSel.value),
                                                   count: Number(epCount.value), seed: Number(epSeed.value) });
      s.episodes = r.episodes || [];
      setOptions(epSel, s.episodes.length
        ? s.episodes.map((e, k) => ({ value: k, label: `${e.episode_id} · L${e.level} · ${e.target_type}` +
                                                     (e.start_distance_m !== undefined ? ` · ${num(e.start_distance_m, 1)} m` : '') }))
        : [{ value: '', label: '(no episode in this house)' }]);
      showEpisodeInfo();
    } catch (e) {
      error.show(e);
    }
    updateButtons();
  }

  function showEpisodeInfo() {
    const e = s.episodes[Number(epSel.value)];
    epInfo.textContent = e ? `find a ${e.target_type} (level ${e.level}, ${e.target_instances ?? '?'} instance(s)); start (${num(e.start.x)}, ${num(e.start.z)}), at most ${e.max_steps} steps` : '';
    updateButtons();
  }

  // ---- the job -----------------------------------------------------------------------------
  async function start() {
    const episode = s.episodes[Number(epSel.value)];
    if (!episode) return;
    error.clear();
    stop();
    Object.assign(s, { job: null, startEv: null, view: null, steps: [], done: null, waiting: false, selected: -1, click: null });
    setState('starting');
    try {
      const r = await startJob('/api/house/run', {
        path: fileSel.value, index: Number(houseSel.value), episode, reasoner: reasoner.value(),
        noise: Number(noise.value) || 0, rationale: rationale.checked, mode: mode.value,
      }, onEvent, (msg) => {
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
    render();
  }

  function stop() {
    if (s.stream) s.stream.close();
    s.stream = null;
  }

  async function control(body) {
    if (!s.job) return;
    error.clear();
    try {
      await controlJob(s.job, body);
      if (body.action !== 'pause') {
        s.waiting = false;
        setState('running');
      }
    } catch (e) {
      error.show(e);
    }
    render();
  }

  async function cancel() {
    if (!s.job) return;
    try {
      await cancelJob(s.job);
    } catch (e) {
      error.show(e);
    }
  }

  function onViewClick(ev) {
    if (!s.waiting || !s.job) return;
    const r = viewImg.getBoundingClientRect();
    const x = Math.min(1, Math.max(0, (ev.clientX - r.left) / r.width));
    const y = Math.min(1, Math.max(0, (ev.clientY - r.top) / r.height));
    const point = [Math.round(x * 1000) / 1000, Math.round(y * 1000) / 1000];
    s.click = point;
    control({ action: 'goto', point });
  }

  function onEvent(name, data) {
    if (name === 'start') {
      Object.assign(s, { startEv: data, view: null, steps: [], done: null, waiting: false, selected: -1 });
      if (data.map && data.map.image) s.map = data.map;
    } else if (name === 'view') {
      s.view = data;
      s.waiting = !!data.waiting;
      if (s.state === 'running' || s.state === 'waiting') setState(s.waiting ? 'waiting' : 'running');
    } else if (name === 'step') {
      s.steps.push(data);
      s.waiting = false;
      s.click = null;
      if (s.state === 'waiting') setState('running');
    } else if (name === 'done') {
      s.done = data;
      s.waiting = false;
      setState('done');
    } else if (name === 'cancelled') {
      s.waiting = false;
      setState('cancelled');
    } else if (name === 'failed') {
      s.waiting = false;
      setState('failed');
      error.show(data.error ? { status: 0, ...data.error } : new Error('the job failed'));
    }
    render();
  }

  function setState(state) {
    s.state = state;
    stateBadge.textContent = state;
    stateBadge.className = `badge ${state === 'done' ? 'good' : state === 'failed' ? 'bad' : state === 'waiting' ? 'warn' : ''}`;
    jobLabel.textContent = s.job ? `job ${s.job}` : '';
    updateButtons();
  }

  function isActive() {
    return ['starting', 'running', 'waiting'].includes(s.state);
  }

  function updateButtons() {
    const active = isActive();
    startBtn.disabled = active || !s.episodes[Number(epSel.value)];
    stepBtn.disabled = !(s.job && s.waiting);
    playBtn.disabled = !(s.job && active);
    pauseBtn.disabled = !(s.job && active && !s.waiting);
    cancelBtn.disabled = !(s.job && active);
  }

  // ---- rendering ---------------------------------------------------------------------------
  function shownStep() {
    if (s.selected >= 0) return s.steps[s.selected];
    return s.steps[s.steps.length - 1] || null;
  }

  function render() {
    updateButtons();
    const st = s.startEv;
    title.textContent = st ? `${st.episode_id ?? ''}: find the ${st.target ?? '?'} in ${st.house ?? '?'}` : '';
    renderMap();
    renderView();
    renderAnswer();
    renderSteps();
    renderDone();
  }

  function renderMap() {
    const m = s.map;
    if (!m) {
      mapImg.removeAttribute('src');
      mapOverlay.replaceChildren();
      return;
    }
    if (mapImg.getAttribute('src') !== m.image) mapImg.src = m.image;
    const W = m.width;
    const H = m.height;
    const ppm = m.pixels_per_m;
    const top = m.top ?? m.origin[1] + H / ppm;
    const px = ([x, z]) => [(x - m.origin[0]) * ppm, (top - z) * ppm];
    const line = (pts) => pts.map((p) => px(p).map((v) => v.toFixed(1)).join(',')).join(' ');
    mapOverlay.setAttribute('viewBox', `0 0 ${W} ${H}`);
    mapOverlay.setAttribute('preserveAspectRatio', 'none');
    mapOverlay.replaceChildren();
    const step = shownStep();
    if (step && step.trajectory && step.trajectory.length > 1)
      mapOverlay.append(svg('polyline', { class: 'traj', points: line(step.trajectory), 'data-testid': 'house-trajectory' }));
    if (step && step.path_F && step.path_F.length > 1)
      mapOverlay.append(svg('polyline', { class: 'path', points: line(step.path_F), 'data-testid': 'house-path' }));
    for (const f of (step && step.frontiers) || []) {
      const [x, y] = px(f);
      mapOverlay.append(svg('circle', { class: 'frontier', cx: x, cy: y, r: 3 }));
    }
    for (const o of (step && step.seen) || []) {
      const [x, y] = px(o.p);
      mapOverlay.append(svg('g', { class: 'seen' }, svg('circle', { cx: x, cy: y, r: 3.5 }),
                            svg('text', { x: x + 5, y: y - 4, text: o.type })));
    }
    if (step && step.subgoal_F) {
      const [x, y] = px(step.subgoal_F);
      mapOverlay.append(svg('g', { class: 'subgoal', 'data-testid': 'house-subgoal' },
                            svg('circle', { cx: x, cy: y, r: 8 }),
                            svg('line', { x1: x - 5, y1: y - 5, x2: x + 5, y2: y + 5 }),
                            svg('line', { x1: x - 5, y1: y + 5, x2: x + 5, y2: y - 5 })));
    }
    const pose = step ? step.pose : s.startEv ? s.startEv.pose : null;
    if (pose) {
      const [x, y] = px([pose[0], pose[1]]);
      const h = pose[2] || 0;
      const deg = (-h * 180) / Math.PI; // heading counter-clockwise from +x with z up the page
      mapOverlay.append(svg('g', { class: 'agent', 'data-testid': 'house-agent', transform: `translate(${x} ${y}) rotate(${deg})` },
                            svg('circle', { r: 6 }), svg('path', { d: 'M 4 -5 L 13 0 L 4 5 z' })));
    }
  }

  function renderView() {
    const src = s.view ? s.view.image : '';
    if (src && viewImg.getAttribute('src') !== src) viewImg.src = src;
    if (!src) viewImg.removeAttribute('src');
    viewWrap.classList.toggle('waiting', s.waiting);
    if (s.click) {
      clickMarker.hidden = false;
      clickMarker.style.left = `${s.click[0] * 100}%`;
      clickMarker.style.top = `${s.click[1] * 100}%`;
    } else clickMarker.hidden = true;
    viewHint.textContent = !s.view ? 'the agent\'s view appears when an episode runs'
      : s.waiting ? `step ${s.view.step}: waiting — press Step for the reasoner's answer, or click a point of the view to go there`
      : `step ${s.view.step}`;
  }

  function renderAnswer() {
    const step = shownStep();
    if (!step) {
      fill(answer, el('p', { class: 'hint', text: 'the reasoner\'s rationale and the subgoal appear after a step' }));
      return;
    }
    fill(answer,
      el('div', { class: 'row' }, el('strong', { text: `step ${step.step}` }),
         badge(step.outcome ?? '?', /blocked|fail|refused|error/.test(String(step.outcome)) ? false : null, 'house-outcome'),
         step.snapped ? badge('snapped', null) : null),
      step.image ? el('div', { class: 'imgwrap small' }, el('img', { testid: 'house-step-img', src: step.image, alt: 'answered view' })) : null,
      el('h4', { text: 'Thought' }),
      el('p', { class: 'thought', testid: 'house-thought', text: step.thought || '(no rationale)' }),
      el('dl', {},
        el('dt', { text: 'action' }), el('dd', { testid: 'house-action', text: step.parsed_action ?? '–' }),
        el('dt', { text: 'proposed' }), el('dd', { testid: 'house-proposed', text: pt(step.proposed) }),
        el('dt', { text: 'subgoal (F)' }), el('dd', { testid: 'house-subgoal-text', text: pt(step.subgoal_F) }),
        el('dt', { text: 'planning' }), el('dd', { text: step.planning || '–' }),
        el('dt', { text: 'actions' }), el('dd', { text: `${step.actions ?? '–'} (${step.actions_total ?? '–'} in all)` }),
        el('dt', { text: 'distance gain' }), el('dd', { text: step.distance_gain_m === null || step.distance_gain_m === undefined ? '–' : `${num(step.distance_gain_m)} m` })),
      el('details', {}, el('summary', { text: 'raw answer' }), el('pre', { testid: 'house-raw-answer', text: step.raw_answer ?? '' })));
  }

  function renderSteps() {
    stepList.replaceChildren(...s.steps.map((st, k) => el('li', {
      testid: 'house-step-row', class: (s.selected < 0 ? k === s.steps.length - 1 : k === s.selected) ? 'current' : '',
      onclick: () => {
        s.selected = s.selected === k ? -1 : k;
        render();
      },
    }, `${st.parsed_action ?? '?'} → ${st.outcome ?? '?'}`)));
  }

  function renderDone() {
    const d = s.done;
    if (!d) {
      fill(doneBox, el('p', { class: 'hint', testid: 'house-done-status',
                              text: s.state === 'cancelled' ? 'the episode was cancelled' : s.state === 'failed' ? 'the episode failed' : 'the outcome appears when the episode ends' }));
      return;
    }
    fill(doneBox,
      el('div', { class: 'row' }, badge(d.success ? 'success' : 'not found', !!d.success, 'house-success'),
         d.stopped !== undefined ? badge(d.stopped ? 'stopped' : 'did not stop', null) : null),
      el('dl', {},
        el('dt', { text: 'steps' }), el('dd', { testid: 'house-done-steps', text: d.steps ?? '–' }),
        el('dt', { text: 'SPL' }), el('dd', { testid: 'house-spl', text: num(d.spl, 3) }),
        el('dt', { text: 'distance gain' }), el('dd', { testid: 'house-distance-gain', text: d.distance_gain_m === null || d.distance_gain_m === undefined ? '–' : `${num(d.distance_gain_m)} m` }),
        el('dt', { text: 'path length' }), el('dd', { text: `${num(d.path_length_m)} m (shortest ${num(d.shortest_m)} m)` }),
        el('dt', { text: 'collisions' }), el('dd', { testid: 'house-collisions', text: d.collisions ?? '–' }),
        el('dt', { text: 'message' }), el('dd', { text: d.message || '–' })),
      el('details', {}, el('summary', { text: 'episode record' }),
         el('pre', { text: JSON.stringify({ ...d, log: d.log ? `(${d.log.length} records)` : undefined }, null, 1) })));
  }

  loadFiles();
  render();
  return { name: 'house' };
}
