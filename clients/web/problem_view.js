// Shows an RFC 9457 problem (a refused request, or a failed job's error) as text: title,
// detail, and one line per offending field with its JSON pointer and rule.
import {el} from './dom.js';

export function problemView(problem) {
  const p = problem && typeof problem === 'object' ? problem : {title: String(problem)};
  const lines = Array.isArray(p.errors) ? p.errors : [];
  return el('div', {class: 'problem', role: 'alert'},
      el('div', {class: 'problem-title'},
          p.status ? `${p.status} ` : '', p.title ?? 'Error'),
      p.detail ? el('div', {class: 'problem-detail'}, p.detail) : null,
      lines.length
          ? el('ul', {class: 'problem-errors'},
              lines.map((e) => el('li', {},
                  el('code', {}, e.pointer ?? e.parameter ?? ''),
                  e.rule ? el('span', {class: 'rule'}, ` ${e.rule}`) : null,
                  ': ', e.message ?? '')))
          : null,
      p.step !== undefined ? el('div', {class: 'problem-where'},
          `step ${p.step}`, p.time !== undefined ? `, t = ${p.time} s` : '') : null);
}
