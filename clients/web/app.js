// The page: the submit form, the job list and the viewer of one job, wired together.
import {setToken, token} from './api.js';
import {byId} from './dom.js';
import {JobList} from './job_list.js';
import {JobView} from './job_view.js';
import {SceneForm} from './scene_form.js';

const view = new JobView({onJob: (job) => jobs.update(job)});
const jobs = new JobList({onSelect: (id) => select(id)});
const form = new SceneForm({
  onSubmitted: (job) => {
    jobs.update(job);
    select(job.id);
  },
});

function select(id) {
  jobs.select(id);
  view.open(id);
}

const tokenInput = byId('api-token');
tokenInput.value = token();
tokenInput.addEventListener('change', () => {
  setToken(tokenInput.value.trim());
  // Without a token a server with --auth required refused the defaults too.
  if (!form.defaults) form.load();
  jobs.refresh();
});

form.load();
jobs.refresh();
