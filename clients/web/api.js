// The page's side of api/openapi.yaml: JSON requests, problem+json errors, a job's event stream.
import {followEvents} from './event_stream.js';

export const FINAL_STATUSES = new Set(['succeeded', 'failed', 'cancelled']);

// A refused request: `problem` holds the RFC 9457 body (type, title, status, detail, errors).
export class ApiError extends Error {
  constructor(status, problem) {
    super(problem.title || `HTTP ${status}`);
    this.status = status;
    this.problem = problem;
  }
}

// A bearer token for a server with --auth required; kept for this browser tab only.
const TOKEN_KEY = 'mitralsph.token';

export function token() {
  return sessionStorage.getItem(TOKEN_KEY) ?? '';
}

export function setToken(value) {
  if (value) sessionStorage.setItem(TOKEN_KEY, value);
  else sessionStorage.removeItem(TOKEN_KEY);
}

function authorization() {
  const t = token();
  return t ? {Authorization: `Bearer ${t}`} : {};
}

async function request(method, path, body) {
  const init = {
    method,
    headers: {Accept: 'application/json, application/problem+json', ...authorization()},
  };
  if (body !== undefined) {
    init.headers['Content-Type'] = 'application/json';
    init.body = JSON.stringify(body);
  }
  let response;
  try {
    response = await fetch(path, init);
  } catch (e) {
    throw new ApiError(0, {title: 'The server cannot be reached', detail: String(e.message || e)});
  }
  const text = await response.text();
  let data = null;
  try {
    data = text ? JSON.parse(text) : null;
  } catch {
    data = null;
  }
  if (!response.ok) {
    const problem = data && typeof data === 'object' && !Array.isArray(data)
        ? data
        : {title: `HTTP ${response.status}`, detail: text.slice(0, 500)};
    throw new ApiError(response.status, problem);
  }
  return data;
}

const job = (id) => `/v1/jobs/${encodeURIComponent(id)}`;

export const api = {
  defaults: () => request('GET', '/v1/scene/defaults'),
  check: (scene) => request('POST', '/v1/scene/check', scene),
  submit: (body) => request('POST', '/v1/jobs', body),
  list: (pageSize = 20) => request('GET', `/v1/jobs?page_size=${pageSize}`),
  job: (id) => request('GET', job(id)),
  scene: (id) => request('GET', `${job(id)}/scene`),
  cancel: (id) => request('POST', `${job(id)}/cancel`),
  snapshots: (id) => request('GET', `${job(id)}/snapshots`),
  frame: (id, index, fields, stride = 1) =>
      request('GET', `${job(id)}/snapshots/${index}?fields=${fields.join(',')}&stride=${stride}`),
};

// Follows a job's Server-Sent Events (`progress`, `snapshot`, `status`) until its final status,
// after which the server ends the stream. Returns a function that stops following.
export function watchJob(id, handlers) {
  return followEvents(`${job(id)}/events`, {
    headers: authorization,
    onState: (connected, problem) => handlers.connection?.(connected, problem),
    onEvent: (event) => {
      const handle = handlers[event.event];
      if (!handle) return undefined;
      let data;
      try {
        data = JSON.parse(event.data);
      } catch {
        return undefined;
      }
      handle(data);
      return event.event === 'status' && FINAL_STATUSES.has(data.status) ? 'stop' : undefined;
    },
  });
}
