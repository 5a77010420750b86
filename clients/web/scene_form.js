// The submit form: the scene's main fields, each bound to a JSON pointer, kept in step with a
// JSON editor that holds the whole scene (the defaults from GET /v1/scene/defaults to begin
// with). The server is the one validator: a field's text goes into the scene as a number when
// it reads as one and as the string typed otherwise, so the server's problem+json names it.
import {api, ApiError} from './api.js';
import {byId, el, setChildren} from './dom.js';
import * as pointer from './json_pointer.js';
import {problemView} from './problem_view.js';

const FIELDS = [
  {ptr: '/resolution/dx', label: 'Particle spacing dx', unit: 'm'},
  {ptr: '/time/end', label: 'End time', unit: 's'},
  {ptr: '/time/output_interval', label: 'Frame interval', unit: 's'},
  {ptr: '/time/cfl', label: 'CFL number', unit: ''},
  {ptr: '/domain/length', label: 'Channel length', unit: 'm'},
  {ptr: '/domain/height', label: 'Channel height', unit: 'm'},
  {ptr: '/domain/left/velocity/amplitude', label: 'Inlet velocity amplitude', unit: 'm/s'},
  {ptr: '/domain/left/velocity/period', label: 'Inlet period', unit: 's'},
  {ptr: '/domain/left/velocity/waveform', label: 'Inlet waveform', unit: '',
    options: ['constant', 'sine', 'ramp']},
  {ptr: '/fluid/density', label: 'Fluid density', unit: 'kg/m³'},
  {ptr: '/fluid/viscosity', label: 'Fluid viscosity', unit: 'Pa s'},
  {ptr: '/method/scheme', label: 'Scheme', unit: '', options: ['isph', 'wcsph']},
  {ptr: '/bodies/0/material/shear_modulus', label: 'Leaflet shear modulus', unit: 'Pa'},
];

function fieldId(ptr) {
  return 'f' + ptr.replaceAll('/', '-');
}

// "0.002" -> 0.002; anything that is not a plain decimal number stays the string typed.
function readValue(text) {
  const t = text.trim();
  return /^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$/.test(t) ? Number(t) : text;
}

export class SceneForm {
  constructor({onSubmitted}) {
    this.onSubmitted = onSubmitted;
    this.defaults = null;
    this.editor = byId('scene-editor');
    this.editorError = byId('editor-error');
    this.leaflet = byId('f-leaflet');
    this.message = byId('form-message');
    this.inputs = new Map();
    this.buildFields();
    this.editor.addEventListener('input', () => this.editorChanged());
    this.leaflet.addEventListener('change', () => this.leafletChanged());
    byId('scene-form').addEventListener('submit', (e) => {
      e.preventDefault();
      this.submit();
    });
    byId('check-scene').addEventListener('click', () => this.check());
    byId('reset-scene').addEventListener('click', () => this.setScene(this.defaults));
  }

  buildFields() {
    const box = byId('scene-fields');
    for (const f of FIELDS) {
      const id = fieldId(f.ptr);
      const input = f.options
          ? el('select', {id, name: f.ptr}, f.options.map((o) => el('option', {value: o}, o)))
          : el('input', {id, name: f.ptr, type: 'text', inputmode: 'decimal',
            autocomplete: 'off', spellcheck: 'false'});
      input.addEventListener('input', () => this.fieldChanged(f, input));
      this.inputs.set(f.ptr, input);
      box.append(el('label', {for: id, title: f.ptr}, f.label,
          f.unit ? el('span', {class: 'unit'}, ` (${f.unit})`) : null), input);
    }
  }

  async load() {
    try {
      this.defaults = await api.defaults();
      this.setScene(this.defaults);
      this.setMessage(null);
    } catch (e) {
      this.showError(e);
    }
  }

  setScene(scene) {
    this.writeEditor(structuredClone(scene));
    this.syncFields(scene);
  }

  readEditor() {
    try {
      const scene = JSON.parse(this.editor.value);
      if (scene === null || typeof scene !== 'object' || Array.isArray(scene))
        throw new SyntaxError('the scene must be a JSON object');
      setChildren(this.editorError);
      return scene;
    } catch (e) {
      setChildren(this.editorError, `JSON: ${e.message}`);
      return null;
    }
  }

  writeEditor(scene) {
    this.editor.value = JSON.stringify(scene, null, 2);
    setChildren(this.editorError);
  }

  // Fields show what the editor holds; a field whose member the scene lacks is disabled.
  syncFields(scene) {
    for (const f of FIELDS) {
      const input = this.inputs.get(f.ptr);
      const present = pointer.has(scene, f.ptr);
      input.disabled = !present;
      const value = present ? pointer.get(scene, f.ptr) : '';
      if (document.activeElement !== input) input.value = value === null ? '' : String(value);
    }
    this.leaflet.checked = Array.isArray(scene.bodies) && scene.bodies.length > 0;
    this.leaflet.disabled = !this.defaults || !Array.isArray(this.defaults.bodies) ||
        this.defaults.bodies.length === 0;
  }

  fieldChanged(field, input) {
    const scene = this.readEditor();
    if (!scene) return;
    pointer.set(scene, field.ptr, field.options ? input.value : readValue(input.value));
    this.writeEditor(scene);
  }

  editorChanged() {
    const scene = this.readEditor();
    if (scene) this.syncFields(scene);
  }

  leafletChanged() {
    const scene = this.readEditor();
    if (!scene) {
      this.leaflet.checked = !this.leaflet.checked;
      return;
    }
    scene.bodies = this.leaflet.checked ? structuredClone(this.defaults.bodies) : [];
    this.writeEditor(scene);
    this.syncFields(scene);
  }

  request() {
    const scene = this.readEditor();
    if (!scene) return null;
    const tags = byId('f-tags').value.split(',').map((t) => t.trim()).filter((t) => t);
    const body = {scene};
    if (tags.length) body.tags = tags;
    const priority = byId('f-priority').value.trim();
    if (priority) body.priority = readValue(priority);
    return body;
  }

  async check() {
    const body = this.request();
    if (!body) return;
    try {
      const c = await api.check(body.scene);
      this.setMessage(el('div', {class: 'check'},
          `${c.particles} particles, ${Number(c.memory_mb).toFixed(1)} MB`,
          c.steps_estimate !== undefined ? `, about ${c.steps_estimate} steps` : '',
          c.fits === false ? ' — over the server\'s memory cap' : ''));
    } catch (e) {
      this.showError(e);
    }
  }

  async submit() {
    const body = this.request();
    if (!body) return;
    const button = byId('submit-job');
    button.disabled = true;
    try {
      const job = await api.submit(body);
      this.setMessage(el('div', {class: 'submitted'}, 'Submitted job ', el('code', {}, job.id)));
      this.onSubmitted(job);
    } catch (e) {
      this.showError(e);
    } finally {
      button.disabled = false;
    }
  }

  showError(e) {
    this.setMessage(e instanceof ApiError ? problemView(e.problem)
                                          : problemView({title: String(e.message || e)}));
  }

  setMessage(node) {
    setChildren(this.message, node);
  }
}
