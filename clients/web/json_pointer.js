// RFC 6901 JSON pointers: the form's fields name the scene members they edit, the same way
// the server's problem+json errors point at the members it refuses.

function tokens(pointer) {
  if (pointer === '') return [];
  if (!pointer.startsWith('/')) throw new Error(`not a JSON pointer: ${pointer}`);
  return pointer.slice(1).split('/').map((t) => t.replaceAll('~1', '/').replaceAll('~0', '~'));
}

function isContainer(value) {
  return value !== null && typeof value === 'object';
}

export function has(doc, pointer) {
  let node = doc;
  for (const t of tokens(pointer)) {
    if (!isContainer(node) || !Object.hasOwn(node, t)) return false;
    node = node[t];
  }
  return true;
}

export function get(doc, pointer) {
  let node = doc;
  for (const t of tokens(pointer)) {
    if (!isContainer(node) || !Object.hasOwn(node, t)) return undefined;
    node = node[t];
  }
  return node;
}

// Sets an existing member or adds one to an existing object; returns false (and changes nothing)
// when the parent is missing, so a field never invents structure the scene does not have.
export function set(doc, pointer, value) {
  const path = tokens(pointer);
  if (path.length === 0) return false;
  const parent = get(doc, path.slice(0, -1).map((t) => '/' + escape(t)).join(''));
  const last = path[path.length - 1];
  if (!isContainer(parent)) return false;
  if (Array.isArray(parent) && !Object.hasOwn(parent, last)) return false;
  parent[last] = value;
  return true;
}

function escape(token) {
  return token.replaceAll('~', '~0').replaceAll('/', '~1');
}
