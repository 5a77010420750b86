// The job being viewed: its status line, its frames behind a time slider, and its event
// stream. A `snapshot` event adds a frame (shown at once while "follow" is on), `progress`
// and `status` refresh the status line. Frame requests are coalesced: while one is in flight
// only the latest frame asked for is fetched next.
import {api, FINAL_STATUSES, watchJob} from './api.js';
import {byId, el, setChildren} from './dom.js';
import {problemView} from './problem_view.js';
import {formatNumber, Viewer} from './viewer.js';

const FIELDS = ['position', 'velocity', 'pressure', 'kind', 'id'];
const MAX_PARTICLES_DRAWN = 60000;
const CACHE_FRAMES = 24;

export class JobView {
  constructor({onJob}) {
    this.onJob = onJob;
    this.viewer = new Viewer(byId('viewer-canvas'), byId('colour-bar'), byId('legend'));
    this.slider = byId('time-slider');
    this.follow = byId('follow-live');
    this.status = byId('viewer-status');
    this.error = byId('viewer-error');
    this.frameLabel = byId('frame-label');
    this.title = byId('viewer-title');
    this.panel = byId('viewer-panel');
    this.stream = byId('stream-state');
    this.job = null;
    this.frames = [];
    this.cache = new Map();
    this.token = null;
    this.unwatch = null;
    this.slider.addEventListener('input', () => {
      this.follow.checked = Number(this.slider.value) === this.frames.length - 1;
      this.showFrame(Number(this.slider.value));
    });
    this.follow.addEventListener('change', () => {
      if (this.follow.checked && this.frames.length) this.showFrame(this.frames.length - 1);
    });
    byId('colour-by').addEventListener('change', (e) => this.viewer.setMode(e.target.value));
    window.addEventListener('resize', () => this.viewer.frame && this.viewer.draw());
  }

  async open(id) {
    this.close();
    // Everything in flight for the job opened before checks this token and stops.
    const token = {id, wanted: null, loading: false, liveFrames: 0};
    this.token = token;
    this.frames = [];
    this.cache.clear();
    this.panel.dataset.liveFrames = '0';
    this.updateSlider();
    setChildren(this.title, 'Job ', el('code', {}, id));
    setChildren(this.error);
    try {
      const [job, scene, list] = await Promise.all([api.job(id), api.scene(id), api.snapshots(id)]);
      if (this.token !== token) return;
      this.viewer.reset(scene?.resolution?.dx);
      this.setJob(job);
      for (const f of list.frames) this.addFrame(f);
      if (this.frames.length) this.showFrame(this.frames.length - 1);
      this.unwatch = watchJob(id, {
        progress: (p) => this.setJob({...this.job, ...p}),
        status: (s) => this.statusChanged(s),
        connection: (connected, problem) => {
          if (this.token !== token) return;
          setChildren(this.stream, connected ? 'live' : 'reconnecting…');
          this.stream.dataset.connected = String(connected);
          if (problem) setChildren(this.error, problemView(problem));
        },
        snapshot: (s) => {
          // How many frames the stream has announced (replayed ones included), for tests.
          this.panel.dataset.liveFrames = String(++token.liveFrames);
          this.addFrame(s);
          if (this.follow.checked) this.showFrame(this.frames.length - 1);
        },
      });
    } catch (e) {
      if (this.token === token) setChildren(this.error, problemView(e.problem ?? {title: String(e)}));
    }
  }

  close() {
    this.unwatch?.();
    this.unwatch = null;
    this.token = null;
  }

  async statusChanged(s) {
    this.setJob({...this.job, status: s.status, error: s.error ?? null});
    // The final numbers (progress 1, frames, finished_at) come with the job itself.
    if (FINAL_STATUSES.has(s.status)) {
      const token = this.token;
      try {
        const job = await api.job(this.job.id);
        if (this.token === token) this.setJob(job);
      } catch {
        // The status line already shows the final status.
      }
    }
  }

  setJob(job) {
    this.job = job;
    const progress = Number(job.progress) || 0;
    setChildren(this.status,
        el('span', {class: `status status-${job.status}`, id: 'viewer-job-status'}, job.status),
        ` ${(100 * progress).toFixed(0)} %, t = ${formatNumber(Number(job.sim_time) || 0)} s`,
        job.step !== undefined ? `, step ${job.step}` : '',
        job.steps_per_s ? `, ${job.steps_per_s.toFixed(1)} steps/s` : '',
        job.eta_s ? `, about ${Math.ceil(job.eta_s)} s to go` : '');
    setChildren(this.error, job.error ? problemView(job.error) : null);
    this.onJob(job);
  }

  // info: a SnapshotInfo from the list ({index}) or a snapshot event ({frame}).
  addFrame(info) {
    const index = info.index ?? info.frame;
    if (this.frames.some((f) => f.index === index)) return;
    this.frames.push({index, time: info.time, step: info.step});
    this.frames.sort((a, b) => a.index - b.index);
    this.updateSlider();
  }

  updateSlider() {
    this.slider.max = String(Math.max(this.frames.length - 1, 0));
    this.slider.disabled = this.frames.length === 0;
    if (this.frames.length === 0) setChildren(this.frameLabel, 'no frames yet');
  }

  async showFrame(position) {
    const token = this.token;
    if (!token) return;
    token.wanted = position;
    if (token.loading) return;
    token.loading = true;
    try {
      while (token.wanted !== null && this.token === token) {
        const k = token.wanted;
        token.wanted = null;
        const info = this.frames[k];
        if (!info) break;
        const frame = await this.fetchFrame(info.index);
        if (this.token !== token) break;
        this.slider.value = String(k);
        setChildren(this.frameLabel,
            `frame ${k + 1} of ${this.frames.length}, t = ${formatNumber(info.time)} s, ` +
            `${frame.count} particles` + (frame.stride > 1 ? ` (every ${frame.stride}th)` : ''));
        this.viewer.show(frame);
      }
    } catch (e) {
      if (this.token === token) setChildren(this.error, problemView(e.problem ?? {title: String(e)}));
    } finally {
      token.loading = false;
    }
  }

  async fetchFrame(index) {
    if (this.cache.has(index)) return this.cache.get(index);
    const particles = Number(this.job?.particles) || 0;
    const stride = Math.max(1, Math.ceil(particles / MAX_PARTICLES_DRAWN));
    const frame = await api.frame(this.job.id, index, FIELDS, stride);
    this.cache.set(index, frame);
    if (this.cache.size > CACHE_FRAMES) this.cache.delete(this.cache.keys().next().value);
    return frame;
  }
}
