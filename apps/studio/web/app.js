// spatialcot studio: the page. Three views (Table, House, Solvers), each a set of calls of the JSON
// API documented in docs/studio.md; the tab is kept in the URL's hash (#table, #house, #solvers).
import { api } from './api.js';
import { el, errorBox } from './ui.js';
import { createTableView } from './table.js';
import { createHouseView } from './house.js';
import { createSolversView } from './solvers.js';

const VIEWS = [
  { name: 'table', label: 'Table', create: createTableView },
  { name: 'house', label: 'House', create: createHouseView },
  { name: 'solvers', label: 'Solvers', create: createSolversView },
];

async function main() {
  const tabs = document.querySelector('[data-testid="tabs"]');
  const views = document.querySelector('#views');
  const version = document.querySelector('[data-testid="version"]');
  const global = errorBox('global-error');
  views.before(global.node);
  let info;
  try {
    info = await api('/api/info');
  } catch (e) {
    global.show(e);
    info = {};
  }
  version.textContent = info.version ? `v${info.version}` : '';
  if (info.data) version.title = `data folders:\n${info.data.join('\n')}`;

  const made = new Map();
  const show = (name) => {
    if (!VIEWS.some((v) => v.name === name)) name = 'table';
    for (const v of VIEWS) {
      let section = made.get(v.name);
      if (v.name === name && !section) {
        section = el('section', { class: 'view', id: `view-${v.name}`, testid: `view-${v.name}` });
        views.append(section);
        section.controller = v.create(section, info);
        made.set(v.name, section);
      }
      if (section) section.hidden = v.name !== name;
    }
    for (const b of tabs.children) b.classList.toggle('on', b.dataset.view === name);
    document.body.dataset.view = name;
  };
  for (const v of VIEWS) {
    tabs.append(el('button', { testid: `tab-${v.name}`, 'data-view': v.name, text: v.label,
                               onclick: () => { location.hash = v.name; } }));
  }
  window.addEventListener('hashchange', () => show(location.hash.slice(1)));
  document.addEventListener('keydown', (ev) => {
    const section = made.get(document.body.dataset.view);
    if (section && section.controller && section.controller.onKey) section.controller.onKey(ev);
  });
  show(location.hash.slice(1) || 'table');
  document.body.dataset.ready = 'true';
}

main();
