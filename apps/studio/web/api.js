// The studio's JSON API (docs/studio.md): every action of the page is one of these calls.

/** An error answer of the API: HTTP status plus the {"error": {code, message}} body. */
export class ApiError extends Error {
  constructor(status, code, message) {
    super(message);
    this.status = status;
    this.code = code;
  }
  toString() {
    return this.status ? `${this.status} ${this.code}: ${this.message}` : `${this.code}: ${this.message}`;
  }
}

/**
 * Calls the API: GET without a body, POST with one (an object is sent as JSON, a string as is).
 * Resolves to the answer's JSON; rejects with an ApiError carrying the server's message.
 */
export async function api(path, body, method) {
  const init = { method: method || (body === undefined ? 'GET' : 'POST'), headers: {} };
  if (body !== undefined) {
    init.headers['Content-Type'] = 'application/json';
    init.body = typeof body === 'string' ? body : JSON.stringify(body);
  }
  let res;
  try {
    res = await fetch(path, init);
  } catch (e) {
    throw new ApiError(0, 'unreachable', `the studio server does not answer (${e.message})`);
  }
  const text = await res.text();
  let data = null;
  try {
    data = text ? JSON.parse(text) : null;
  } catch {
    data = null;
  }
  if (!res.ok) {
    const err = data && data.error;
    throw new ApiError(res.status, (err && err.code) || `http_${res.status}`,
                       (err && err.message) || text || res.statusText);
  }
  if (data === null) throw new ApiError(res.status, 'bad_answer', `${path}: the answer is not JSON`);
  return data;
}

const TERMINAL = ['done', 'cancelled', 'failed'];

/**
 * Follows a job's server-sent events. `onEvent(name, data)` gets every event (start, view, step,
 * done, cancelled, failed); the stream is closed after a terminal one. The server replays a job's
 * events from the first on every connection, so after an automatic reconnect the job's `start`
 * arrives again: views reset their state on `start`. `onLost(message)` is called when the stream
 * is closed for good without a terminal event.
 */
export function followJob(eventsUrl, onEvent, onLost) {
  const source = new EventSource(eventsUrl);
  let over = false;
  const names = ['start', 'view', 'step', ...TERMINAL];
  for (const name of names) {
    source.addEventListener(name, (ev) => {
      if (over) return;
      let data;
      try {
        data = ev.data ? JSON.parse(ev.data) : {};
      } catch {
        data = { error: { code: 'bad_event', message: `event '${name}' is not JSON: ${ev.data}` } };
      }
      if (TERMINAL.includes(name)) {
        over = true;
        source.close();
      }
      onEvent(name, data);
    });
  }
  source.onerror = () => {
    if (!over && source.readyState === EventSource.CLOSED) {
      over = true;
      if (onLost) onLost('the event stream was closed before the job ended');
    }
  };
  return {
    close() {
      over = true;
      source.close();
    },
  };
}

/**
 * Starts a job (POST `path` with `body`) and follows its events with followJob. Resolves to
 * `{ id, stream }` (the job's id, the stream to close) once the server has taken the job; rejects
 * with the ApiError of a refused start.
 */
export async function startJob(path, body, onEvent, onLost) {
  const r = await api(path, body);
  return { id: r.job, stream: followJob(r.events, onEvent, onLost) };
}

/** Asks the server to cancel job `id`. */
export function cancelJob(id) {
  return api(`/api/jobs/${encodeURIComponent(id)}/cancel`, {});
}

/** Sends a control message (`{action: 'step' | 'play' | 'pause' | 'goto', ...}`) to job `id`. */
export function controlJob(id, body) {
  return api(`/api/jobs/${encodeURIComponent(id)}/control`, body);
}

/** Offers `data` (an object, written as JSON) as a download named `name`. */
export function download(name, data) {
  const blob = new Blob([JSON.stringify(data, null, 2) + '\n'], { type: 'application/json' });
  const url = URL.createObjectURL(blob);
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}
