// The HySeLAM map viewer: reads the HTTP port's JSON (docs/http.md), draws
// the map in its own frame (metres, y up) as SVG, and follows the live
// event stream. No build step, no dependencies.
//
// URL: /?map=NAME_OR_ID#token=TOKEN (the token only when the server has
// tokens; it stays in the fragment, which is never sent to the server).

const SVG = 'http://www.w3.org/2000/svg';
const params = new URLSearchParams(location.search);
const token = new URLSearchParams(location.hash.slice(1)).get('token');

// What the viewer knows, kept current by the event stream.
const state = {
  mapId: null,
  info: null,
  places: new Map(),       // id -> Place
  connections: new Map(),  // id -> Connection
  objects: new Map(),      // id -> ObjectInstance
  robots: new Map(),       // robot id -> {robot, pose}
  asks: new Map(),         // event id -> AskForName
  selected: null,
  view: null,              // the SVG viewBox: {x, y, w, h}
  source: null,
  gridKey: null,           // which gridmap picture is drawn
  retry: 1000,             // ms before the next reconnection attempt
};
// For tests and the curious: what is on screen and when it got there.
window.hyselamViewer = { state, firstPaintMs: null, events: 0 };

async function api(path) {
  const headers = token ? { Authorization: `Bearer ${token}` } : {};
  const response = await fetch(path, { headers });
  const body = await response.json().catch(() => ({}));
  if (!response.ok) {
    const message = body.error ? body.error.message : response.statusText;
    throw new Error(`${path}: ${response.status} ${message}`);
  }
  return body;
}

function el(name, attributes = {}, parent = null) {
  const node = document.createElementNS(SVG, name);
  for (const [key, value] of Object.entries(attributes)) node.setAttribute(key, value);
  if (parent) parent.appendChild(node);
  return node;
}

function html(tag, text, parent, className) {
  const node = document.createElement(tag);
  if (text !== undefined) node.textContent = text;
  if (className) node.className = className;
  if (parent) parent.appendChild(node);
  return node;
}

// Map frame (y up) to SVG (y down).
const sx = (p) => p.x || 0;
const sy = (p) => -(p.y || 0);

function nameOf(place) {
  const name = (place.words || []).find((w) => w.role === 'WORD_ROLE_NAME');
  return name ? name.text : '';
}
function aliasesOf(place) {
  return (place.words || []).filter((w) => w.role === 'WORD_ROLE_ALIAS').map((w) => w.text);
}
function placeClass(place) {
  if (place.kind === 'PLACE_KIND_CORRIDOR') return 'corridor';
  if (place.kind === 'PLACE_KIND_VIRTUAL') return 'virtual';
  const name = (place.words || []).find((w) => w.role === 'WORD_ROLE_NAME');
  if (!name) return 'room unnamed';
  return name.confirmed ? 'room confirmed' : 'room named';
}

// --- Drawing -------------------------------------------------------------

function drawGrid() {
  const layer = document.getElementById('grid');
  const grid = state.info && state.info.gridmap;
  // The picture is fetched again only when the gridmap itself changed.
  const key = grid ? `${state.mapId}/${grid.revision || 0}/${grid.width}x${grid.height}` : '';
  if (key === state.gridKey) return;
  state.gridKey = key;
  layer.replaceChildren();
  if (!grid || !(grid.resolution > 0) || !(grid.width > 0)) return;
  const origin = grid.origin || {};
  const w = grid.width * grid.resolution;
  const h = grid.height * grid.resolution;
  const x0 = origin.x || 0;
  const y0 = origin.y || 0;
  const image = el('image', {
    href: withToken(`/api/v1/maps/${state.mapId}/render.png?grid=1&v=${grid.revision || 0}`),
    x: x0, y: -(y0 + h), width: w, height: h,
    preserveAspectRatio: 'none', style: 'image-rendering: pixelated',
  }, layer);
  if (origin.yaw) {
    image.setAttribute('transform', `rotate(${(-origin.yaw * 180) / Math.PI} ${x0} ${-y0})`);
  }
}

function drawPlaces() {
  const shapes = document.getElementById('places');
  const labels = document.getElementById('labels');
  shapes.replaceChildren();
  labels.replaceChildren();
  for (const place of state.places.values()) {
    const points = ((place.polygon && place.polygon.points) || []).map((p) => `${sx(p)},${sy(p)}`);
    if (points.length >= 3) {
      const shape = el('polygon', {
        points: points.join(' '),
        class: `place ${placeClass(place)}${place.id === state.selected ? ' selected' : ''}`,
        'data-place': place.id,
      }, shapes);
      shape.addEventListener('click', (event) => { event.stopPropagation(); select(place.id); });
      el('title', {}, shape).textContent = nameOf(place) || '(no name)';
    }
    const name = nameOf(place);
    if (!name) continue;
    const c = place.center || {};
    const text = el('text', { x: sx(c), y: sy(c), class: 'label', 'data-label': place.id }, labels);
    text.textContent = name;
    for (const alias of aliasesOf(place)) {
      const line = el('tspan', { x: sx(c), dy: '0.55', class: 'alias' }, text);
      line.textContent = alias;
    }
  }
}

function drawDoors() {
  const layer = document.getElementById('doors');
  layer.replaceChildren();
  for (const connection of state.connections.values()) {
    const door = connection.door || {};
    if (door.jambA && door.jambB && (door.jambA.x !== door.jambB.x || door.jambA.y !== door.jambB.y)) {
      el('line', {
        x1: sx(door.jambA), y1: sy(door.jambA), x2: sx(door.jambB), y2: sy(door.jambB), class: 'door',
      }, layer);
    } else if (door.center) {
      el('circle', { cx: sx(door.center), cy: sy(door.center), r: 0.15, class: 'door' }, layer);
    }
  }
}

// Where to draw an object: its own position when it has one, else the
// place its relations lead to ("on the table", the table "at" the
// kitchen), a little off the place's centre so its name stays readable.
function objectPoint(object, depth = 0) {
  if (object.position) return object.position;
  if (depth > 8) return null;
  for (const relation of object.relations || []) {
    if (relation.placeId && state.places.has(relation.placeId)) {
      const c = state.places.get(relation.placeId).center || {};
      return { x: (c.x || 0) + 0.6, y: (c.y || 0) - 0.6 - 0.4 * depth };
    }
    if (relation.objectId && state.objects.has(relation.objectId)) {
      const base = objectPoint(state.objects.get(relation.objectId), depth + 1);
      if (base) return { x: base.x + 0.35, y: base.y };
    }
  }
  return null;
}

function drawObjects() {
  const layer = document.getElementById('objects');
  layer.replaceChildren();
  for (const object of state.objects.values()) {
    const p = objectPoint(object);
    if (!p) continue;
    const mark = el('rect', {
      x: sx(p) - 0.15, y: sy(p) - 0.15, width: 0.3, height: 0.3, class: 'object',
      'data-object': object.id,
    }, layer);
    el('title', {}, mark).textContent = object.name || object.type;
  }
}

function drawRobots() {
  const layer = document.getElementById('robots');
  layer.replaceChildren();
  const list = document.getElementById('robot-list');
  list.replaceChildren();
  for (const [id, entry] of state.robots) {
    const pose = entry.pose && entry.pose.pose;
    const name = entry.robot ? entry.robot.name : id;
    const place = entry.pose && state.places.get(entry.pose.placeId);
    html('li', `${name}: ${place ? nameOf(place) || '(a place with no name)' : 'not in a place'}`, list);
    if (!pose) continue;
    const g = el('g', {
      class: 'robot', 'data-robot': id,
      transform: `translate(${sx(pose)} ${sy(pose)})`,
    }, layer);
    el('circle', { r: 0.3, class: 'robot' }, g);
    const yaw = pose.yaw || 0;
    el('line', { x1: 0, y1: 0, x2: 0.5 * Math.cos(yaw), y2: -0.5 * Math.sin(yaw), class: 'heading' }, g);
    el('text', { x: 0.4, y: -0.4, class: 'robot-name' }, g).textContent = name;
  }
  if (!list.children.length) html('li', 'none', list, 'hint');
}

function drawAsks() {
  const list = document.getElementById('asks');
  list.replaceChildren();
  for (const ask of state.asks.values()) {
    const robot = state.robots.get(ask.robotId);
    const who = robot && robot.robot ? robot.robot.name : ask.robotId;
    html('li', `${who} is in a place with no name: what is it called?`, list);
  }
  if (!list.children.length) html('li', 'none', list, 'hint');
}

function drawAll() {
  document.getElementById('map-version').textContent =
    state.info ? `version ${state.info.version}` : '';
  drawGrid();
  drawPlaces();
  drawDoors();
  drawObjects();
  drawRobots();
  drawAsks();
  if (state.selected) showDetails(state.selected);
}

// --- Pan and zoom --------------------------------------------------------

function fitView() {
  let minX = Infinity, minY = Infinity, maxX = -Infinity, maxY = -Infinity;
  const grow = (p) => {
    minX = Math.min(minX, sx(p)); maxX = Math.max(maxX, sx(p));
    minY = Math.min(minY, sy(p)); maxY = Math.max(maxY, sy(p));
  };
  for (const place of state.places.values()) {
    for (const p of (place.polygon && place.polygon.points) || []) grow(p);
  }
  const grid = state.info && state.info.gridmap;
  if (!Number.isFinite(minX) && grid && grid.resolution > 0) {
    const o = grid.origin || {};
    grow({ x: o.x || 0, y: o.y || 0 });
    grow({ x: (o.x || 0) + grid.width * grid.resolution, y: (o.y || 0) + grid.height * grid.resolution });
  }
  if (!Number.isFinite(minX)) { minX = -5; minY = -5; maxX = 5; maxY = 5; }
  const margin = 1;
  state.view = { x: minX - margin, y: minY - margin, w: maxX - minX + 2 * margin, h: maxY - minY + 2 * margin };
  applyView();
}

function applyView() {
  const v = state.view;
  document.getElementById('map').setAttribute('viewBox', `${v.x} ${v.y} ${v.w} ${v.h}`);
}

function setUpPanZoom() {
  const svg = document.getElementById('map');
  let drag = null;
  const toWorld = (event) => {
    const r = svg.getBoundingClientRect();
    const scale = Math.max(state.view.w / r.width, state.view.h / r.height);
    return { scale, r };
  };
  svg.addEventListener('wheel', (event) => {
    event.preventDefault();
    const { r } = toWorld(event);
    const factor = Math.exp(event.deltaY * 0.001);
    const fx = (event.clientX - r.left) / r.width;
    const fy = (event.clientY - r.top) / r.height;
    const v = state.view;
    const w = v.w * factor, h = v.h * factor;
    state.view = { x: v.x + (v.w - w) * fx, y: v.y + (v.h - h) * fy, w, h };
    applyView();
  }, { passive: false });
  svg.addEventListener('pointerdown', (event) => {
    drag = { x: event.clientX, y: event.clientY, view: { ...state.view }, moved: false };
    svg.classList.add('dragging');
  });
  svg.addEventListener('pointermove', (event) => {
    if (!drag) return;
    const { scale } = toWorld(event);
    const dx = (event.clientX - drag.x) * scale, dy = (event.clientY - drag.y) * scale;
    if (Math.abs(dx) + Math.abs(dy) > 0) drag.moved = true;
    state.view = { ...drag.view, x: drag.view.x - dx, y: drag.view.y - dy };
    applyView();
  });
  const end = () => { drag = null; svg.classList.remove('dragging'); };
  svg.addEventListener('pointerup', end);
  svg.addEventListener('pointerleave', end);
}

// --- Details of a place --------------------------------------------------

function select(placeId) {
  state.selected = placeId;
  drawPlaces();
  showDetails(placeId);
}

let descriptionsCache = null;

async function showDetails(placeId) {
  const panel = document.getElementById('details');
  const place = state.places.get(placeId);
  panel.replaceChildren();
  if (!place) {
    html('p', 'That place is gone from the map.', panel, 'hint');
    return;
  }
  html('h2', nameOf(place) || '(no name)', panel);
  const facts = html('dl', undefined, panel);
  const fact = (key, value) => { html('dt', key, facts); html('dd', value, facts); };
  fact('id', place.id);
  fact('kind', (place.kind || '').replace('PLACE_KIND_', '').toLowerCase());
  if (place.category) fact('category', place.category);
  fact('area', `${(place.area || 0).toFixed(1)} m²`);
  fact('version', place.version);
  html('h2', 'Words', panel);
  if (!(place.words || []).length) html('p', 'none yet', panel, 'hint');
  for (const word of place.words || []) {
    const line = html('div', undefined, panel, 'word');
    html('strong', word.text, line);
    const role = (word.role || '').replace('WORD_ROLE_', '').toLowerCase();
    const source = (word.source || '').replace('WORD_SOURCE_', '').toLowerCase();
    html('div', `${role}, from ${source || 'unknown'}${word.speaker ? ` (${word.speaker})` : ''}` +
      `${word.confirmed ? ', confirmed' : ', not confirmed'}` +
      `${word.mergeVersion && word.mergeVersion !== '0' ? `, merged at version ${word.mergeVersion}` : ''}`,
    line, 'meta');
  }
  html('h2', 'Descriptions that named it', panel);
  const list = html('div', undefined, panel);
  try {
    if (!descriptionsCache || descriptionsCache.version !== state.info.version) {
      const got = await api(`/api/v1/maps/${state.mapId}/descriptions`);
      descriptionsCache = { version: state.info.version, descriptions: got.descriptions || [] };
    }
    const naming = descriptionsCache.descriptions.filter((d) =>
      ((d.merge && d.merge.matches) || []).some((m) => (m.placeIds || []).includes(placeId)));
    if (!naming.length) html('p', 'none', list, 'hint');
    for (const d of naming) {
      html('div', `${d.speaker || 'someone'} said:`, list, 'meta');
      html('blockquote', d.text, list);
    }
  } catch (error) {
    html('p', String(error.message), list, 'hint');
  }
}

// --- Live updates --------------------------------------------------------

function withToken(path) {
  if (!token) return path;
  return `${path}${path.includes('?') ? '&' : '?'}access_token=${encodeURIComponent(token)}`;
}

function applySnapshot(snapshot) {
  state.info = snapshot.info;
  state.places = new Map((snapshot.places || []).map((p) => [p.id, p]));
  state.connections = new Map((snapshot.connections || []).map((c) => [c.id, c]));
  state.objects = new Map((snapshot.objects || []).map((o) => [o.id, o]));
}

function applyDelta(delta) {
  for (const p of delta.placesChanged || []) state.places.set(p.id, p);
  for (const id of delta.placesRemoved || []) state.places.delete(id);
  for (const c of delta.connectionsChanged || []) state.connections.set(c.id, c);
  for (const id of delta.connectionsRemoved || []) state.connections.delete(id);
  for (const o of delta.objectsChanged || []) state.objects.set(o.id, o);
  for (const id of delta.objectsRemoved || []) state.objects.delete(id);
  if (state.info) state.info.version = delta.version;
}

async function refreshRobots() {
  const got = await api(`/api/v1/maps/${state.mapId}/robots`);
  for (const robotState of got.robots || []) {
    const pose = (robotState.poses || []).find((p) => p.mapId === state.mapId);
    state.robots.set(robotState.robot.id, { robot: robotState.robot, pose });
  }
}

// Redraws at most once per animation frame, however fast events come.
let redrawPending = false;
function scheduleRedraw(what) {
  scheduleRedraw.what = new Set([...(scheduleRedraw.what || []), ...what]);
  if (redrawPending) return;
  redrawPending = true;
  requestAnimationFrame(() => {
    redrawPending = false;
    const todo = scheduleRedraw.what;
    scheduleRedraw.what = new Set();
    if (todo.has('all')) drawAll();
    else {
      if (todo.has('robots')) drawRobots();
      if (todo.has('asks')) drawAsks();
    }
  });
}

function follow() {
  if (state.source) state.source.close();
  const source = new EventSource(withToken(`/api/v1/maps/${state.mapId}/events`));
  state.source = source;
  const live = document.getElementById('live');
  source.onopen = () => {
    live.textContent = 'live';
    live.className = 'live on';
    state.retry = 1000;
    // The stream sends the asks open now: ones withdrawn while it was
    // away must not linger.
    state.asks.clear();
    scheduleRedraw(['asks']);
  };
  source.onerror = () => {
    live.textContent = 'reconnecting';
    live.className = 'live off';
    // The browser retries by itself after a network error, not after an
    // HTTP refusal (503 when the server is full, 401/403, 404): then try
    // again, less and less often.
    if (source.readyState === EventSource.CLOSED && state.source === source) {
      setTimeout(() => { if (state.source === source) follow(); }, state.retry);
      state.retry = Math.min(30000, state.retry * 2);
    }
  };
  const count = () => { window.hyselamViewer.events += 1; };
  source.addEventListener('snapshot', (event) => {
    count();
    applySnapshot(JSON.parse(event.data).snapshot);
    scheduleRedraw(['all']);
  });
  source.addEventListener('delta', (event) => {
    count();
    applyDelta(JSON.parse(event.data).delta);
    scheduleRedraw(['all']);
  });
  source.addEventListener('pose', async (event) => {
    count();
    const pose = JSON.parse(event.data).pose;
    if (pose.mapId !== state.mapId) return;
    const known = state.robots.get(pose.robotId);
    state.robots.set(pose.robotId, { robot: known && known.robot, pose });
    if (!known) await refreshRobots().catch(() => {});
    scheduleRedraw(['robots']);
  });
  source.addEventListener('ask', (event) => {
    count();
    const ask = JSON.parse(event.data).askForName;
    if (ask.cancelled) state.asks.delete(ask.eventId);
    else state.asks.set(ask.eventId, ask);
    scheduleRedraw(['asks']);
  });
  source.addEventListener('dropped', () => {
    // The server dropped a stream that fell behind: start again cleanly.
    source.close();
    setTimeout(() => loadOrRetry(state.mapId), 1000);
  });
  source.addEventListener('deleted', () => {
    source.close();
    live.textContent = 'map deleted';
    document.getElementById('details').textContent = 'This map was deleted.';
  });
}

async function load(mapRef) {
  const started = performance.now();
  const got = await api(`/api/v1/maps/${encodeURIComponent(mapRef)}`);
  state.mapId = got.map.id;
  state.gridKey = null;
  applySnapshot({ ...got.contents, info: got.map });
  state.robots = new Map();
  await refreshRobots();
  // The open asks, as Watch, need a role that may watch (not a robot's).
  const asks = await api(`/api/v1/maps/${state.mapId}/asks`).catch(() => ({ asks: [] }));
  state.asks = new Map((asks.asks || []).map((a) => [a.eventId, a]));
  drawAll();
  fitView();
  if (window.hyselamViewer.firstPaintMs === null) {
    window.hyselamViewer.firstPaintMs = performance.now() - started;
  }
  follow();
  document.body.dataset.ready = 'true';
}

// Loads a map; on failure (the server restarting, say) tries again.
async function loadOrRetry(mapRef, delay = 1000) {
  try {
    await load(mapRef);
  } catch (error) {
    document.getElementById('details').textContent = `${error.message}; trying again`;
    setTimeout(() => loadOrRetry(mapRef, Math.min(30000, delay * 2)), delay);
  }
}

async function main() {
  setUpPanZoom();
  document.getElementById('map').addEventListener('click', () => {
    state.selected = null;
    drawPlaces();
  });
  const picker = document.getElementById('map-select');
  try {
    const { maps = [] } = await api('/api/v1/maps');
    for (const m of maps) {
      const option = html('option', m.name, picker);
      option.value = m.id;
    }
    if (!maps.length) {
      document.getElementById('details').textContent = 'This server has no map yet.';
      return;
    }
    const wanted = params.get('map');
    const chosen = maps.find((m) => m.id === wanted || m.name === wanted) || maps[0];
    picker.value = chosen.id;
    picker.addEventListener('change', () => load(picker.value));
    await load(chosen.id);
  } catch (error) {
    document.getElementById('details').textContent = String(error.message);
  }
}

main();
