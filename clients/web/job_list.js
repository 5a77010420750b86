// The job list: the newest jobs with their live status. The list is polled (one cheap GET
// every couple of seconds), and the job being viewed also updates its row from its event
// stream as events arrive.
import {api, FINAL_STATUSES} from './api.js';
import {byId, el, setChildren} from './dom.js';
import {problemView} from './problem_view.js';

const POLL_MS = 2000;
const KNOWN_STATUSES = new Set(['queued', 'running', 'succeeded', 'failed', 'cancelled']);

export class JobList {
  constructor({onSelect}) {
    this.onSelect = onSelect;
    this.list = byId('job-list');
    this.error = byId('job-list-error');
    this.jobs = [];
    this.selected = null;
    this.timer = null;
    document.addEventListener('visibilitychange', () => {
      if (!document.hidden) this.refresh();
    });
  }

  async refresh() {
    clearTimeout(this.timer);
    try {
      const page = await api.list();
      this.jobs = page.jobs;
      setChildren(this.error);
      this.render();
    } catch (e) {
      setChildren(this.error, problemView(e.problem ?? {title: String(e.message || e)}));
    }
    if (!document.hidden) this.timer = setTimeout(() => this.refresh(), POLL_MS);
  }

  // A fresher view of one job (from its event stream, or just submitted).
  update(job) {
    const i = this.jobs.findIndex((j) => j.id === job.id);
    if (i >= 0) this.jobs[i] = {...this.jobs[i], ...job};
    else this.jobs.unshift(job);
    this.render();
  }

  select(id) {
    this.selected = id;
    this.render();
  }

  render() {
    if (this.jobs.length === 0) {
      setChildren(this.list, el('li', {class: 'empty'}, 'No jobs yet.'));
      return;
    }
    setChildren(this.list, this.jobs.map((job) => this.row(job)));
  }

  row(job) {
    const status = KNOWN_STATUSES.has(job.status) ? job.status : 'unknown';
    const progress = Number(job.progress) || 0;
    const canCancel = !FINAL_STATUSES.has(job.status);
    return el('li', {
      class: 'job' + (job.id === this.selected ? ' selected' : ''),
      dataset: {jobId: job.id, status},
      tabindex: 0,
      onclick: () => this.onSelect(job.id),
      onkeydown: (e) => {
        if (e.key === 'Enter') this.onSelect(job.id);
      },
    },
    el('code', {class: 'job-id'}, job.id),
    el('span', {class: `status status-${status}`}, job.status),
    el('progress', {max: 1, value: progress, title: `${(100 * progress).toFixed(0)} %`}),
    el('span', {class: 'job-time'}, `t = ${fmt(job.sim_time)} / ${fmt(job.end_time)} s`),
    el('span', {class: 'tags'},
        (job.tags ?? []).map((t) => el('span', {class: 'tag'}, t))),
    job.error ? el('span', {class: 'job-error'}, job.error.title ?? '') : null,
    canCancel
        ? el('button', {
          type: 'button', class: 'cancel',
          onclick: async (e) => {
            e.stopPropagation();
            try {
              this.update(await api.cancel(job.id));
            } catch (err) {
              setChildren(this.error, problemView(err.problem ?? {title: String(err)}));
            }
          },
        }, 'Cancel')
        : null);
  }
}

function fmt(x) {
  return typeof x === 'number' ? Number(x.toPrecision(3)).toString() : '–';
}
