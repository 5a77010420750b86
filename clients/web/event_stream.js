// Server-Sent Events read with fetch rather than EventSource, because EventSource cannot send
// an Authorization header (a server with --auth required needs one on every route but / and
// /healthz). Like EventSource it reconnects after a dropped connection, with Last-Event-ID, so
// the server replays what was missed (its event ids are persisted).

const RETRY_MS = 2000;
const MAX_RETRY_MS = 30000;

// Splits a text/event-stream into events {id, event, data}; comments (": heartbeat") and
// `retry:` lines update nothing but the retry delay.
export class EventParser {
  constructor(onEvent) {
    this.onEvent = onEvent;
    this.buffer = '';
    this.reset();
    this.retryMs = null;
  }

  reset() {
    this.id = null;
    this.type = '';
    this.data = [];
  }

  push(text) {
    this.buffer += text;
    let end;
    while ((end = this.buffer.search(/\r\n|\r|\n/)) >= 0) {
      const line = this.buffer.slice(0, end);
      const eol = this.buffer.startsWith('\r\n', end) ? 2 : 1;
      // A lone \r at the end of a chunk may be the first half of \r\n: wait for more.
      if (eol === 1 && this.buffer[end] === '\r' && end + 1 === this.buffer.length) break;
      this.buffer = this.buffer.slice(end + eol);
      this.line(line);
    }
  }

  line(line) {
    if (line === '') {
      if (this.data.length)
        this.onEvent({id: this.id, event: this.type || 'message', data: this.data.join('\n')});
      this.reset();
      return;
    }
    if (line.startsWith(':')) return;
    const colon = line.indexOf(':');
    const field = colon < 0 ? line : line.slice(0, colon);
    let value = colon < 0 ? '' : line.slice(colon + 1);
    if (value.startsWith(' ')) value = value.slice(1);
    if (field === 'data') this.data.push(value);
    else if (field === 'event') this.type = value;
    else if (field === 'id') this.id = value;
    else if (field === 'retry' && /^\d+$/.test(value)) this.retryMs = Number(value);
  }
}

// Follows `url` until `onEvent` returns 'stop' or the returned stop function is called.
// `headers()` gives the request headers for each (re)connection; `onState(connected, error)`
// reports the connection.
export function followEvents(url, {headers, onEvent, onState}) {
  const controller = new AbortController();
  let lastId = null;
  let stopped = false;
  let delay = RETRY_MS;

  const stop = () => {
    stopped = true;
    controller.abort();
  };

  (async () => {
    while (!stopped) {
      let finished = false;
      try {
        const h = {...headers(), Accept: 'text/event-stream'};
        if (lastId !== null) h['Last-Event-ID'] = lastId;
        const response = await fetch(url, {headers: h, signal: controller.signal,
          cache: 'no-store'});
        if (!response.ok) {
          let problem = null;
          try {
            problem = await response.json();
          } catch {
            problem = {title: `HTTP ${response.status}`};
          }
          onState?.(false, problem);
          // A refusal (no such job, bad token) will not change by retrying; a full server
          // (429, 503) may, after a while.
          if (response.status !== 429 && response.status !== 503) return;
          delay = Math.min(MAX_RETRY_MS, delay * 2);
        } else {
          onState?.(true, null);
          delay = RETRY_MS;
          const parser = new EventParser((e) => {
            if (e.id !== null) lastId = e.id;
            if (onEvent(e) === 'stop') finished = true;
          });
          const reader = response.body.getReader();
          const decoder = new TextDecoder();
          while (!finished && !stopped) {
            const {value, done} = await reader.read();
            if (done) break;
            parser.push(decoder.decode(value, {stream: true}));
          }
          if (parser.retryMs !== null) delay = parser.retryMs;
          if (finished) {
            reader.cancel().catch(() => {});
            return;
          }
          onState?.(false, null);
        }
      } catch (e) {
        if (stopped) return;
        onState?.(false, {title: 'The event stream broke', detail: String(e.message || e)});
      }
      await new Promise((resolve) => setTimeout(resolve, delay));
    }
  })();
  return stop;
}
