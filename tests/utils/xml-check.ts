/**
 * A strict little XML reader for tests of generated documents: enough of XML 1.0 to tell
 * whether a file an SVG viewer will parse is well-formed (balanced tags, quoted attributes, no
 * bare `<` or `&`, one root), without a DOM.
 */

export interface XMLElement {
  name: string;
  attributes: Record<string, string>;
  children: XMLElement[];
  /** The character data directly inside, entities decoded. */
  text: string;
}

const ENTITY: Readonly<Record<string, string>> = {
  amp: '&',
  lt: '<',
  gt: '>',
  quot: '"',
  apos: "'",
};

const NAME = '[A-Za-z_][\\w.:-]*';
const DECLARATION = /^<\?xml version="1\.0" encoding="UTF-8"\?>\n/;
const TAG = new RegExp(`<(/?)(${NAME})((?:\\s+${NAME}="[^"]*")*)\\s*(/?)>`, 'y');
const ATTRIBUTE = new RegExp(`(${NAME})="([^"]*)"`, 'g');

/**
 * Parses `source` (an XML declaration, then one root element), throwing an Error that says
 * where it is malformed.
 */
export function parseXML(source: string): XMLElement {
  const head = DECLARATION.exec(source);
  if (head === null) throw new Error('xml: no XML declaration at the start');
  const forbidden = forbiddenAt(source);
  if (forbidden >= 0) {
    throw new Error(
      `xml: character U+${source.charCodeAt(forbidden).toString(16)} at ${forbidden}`,
    );
  }
  const stack: XMLElement[] = [];
  let root: XMLElement | undefined;
  let i = head[0].length;
  while (i < source.length) {
    const lt = source.indexOf('<', i);
    const text = source.slice(i, lt < 0 ? source.length : lt);
    if (stack.length > 0) stack[stack.length - 1].text += decode(text, i);
    else if (text.trim() !== '') throw new Error(`xml: text outside the root at ${i}`);
    if (lt < 0) break;
    TAG.lastIndex = lt;
    const tag = TAG.exec(source);
    if (tag === null) throw new Error(`xml: malformed tag at ${lt}: ${source.slice(lt, lt + 40)}`);
    const [whole, closing, name, attributeText, selfClosing] = tag;
    i = lt + whole.length;
    if (closing) {
      const open = stack.pop();
      if (open?.name !== name) throw new Error(`xml: </${name}> at ${lt} closes ${open?.name}`);
      if (stack.length === 0) root = open;
      continue;
    }
    if (root !== undefined) throw new Error(`xml: a second root <${name}> at ${lt}`);
    const attributes: Record<string, string> = {};
    for (const [, key, value] of attributeText.matchAll(ATTRIBUTE)) {
      if (key in attributes) throw new Error(`xml: attribute ${key} twice at ${lt}`);
      if (value.includes('<')) throw new Error(`xml: < in attribute ${key} at ${lt}`);
      attributes[key] = decode(value, lt);
    }
    const element: XMLElement = { name, attributes, children: [], text: '' };
    if (stack.length > 0) stack[stack.length - 1].children.push(element);
    if (selfClosing) {
      if (stack.length === 0) root = element;
    } else {
      stack.push(element);
    }
  }
  if (stack.length > 0) throw new Error(`xml: <${stack[stack.length - 1].name}> is not closed`);
  if (root === undefined) throw new Error('xml: no root element');
  return root;
}

/** Where `source` has a character XML 1.0 does not allow (lone surrogates aside), else -1. */
function forbiddenAt(source: string): number {
  for (let i = 0; i < source.length; i++) {
    const c = source.charCodeAt(i);
    if ((c < 0x20 && c !== 0x09 && c !== 0x0a && c !== 0x0d) || c === 0xfffe || c === 0xffff) {
      return i;
    }
  }
  return -1;
}

function decode(text: string, at: number): string {
  return text.replace(/&([^;]*);|&/g, (match, name: string | undefined) => {
    const value = name === undefined ? undefined : ENTITY[name];
    if (value === undefined) throw new Error(`xml: bare or unknown entity ${match} near ${at}`);
    return value;
  });
}

/** The elements named `name` in the tree under `root`, in document order. */
export function findAll(root: XMLElement, name: string): XMLElement[] {
  const out: XMLElement[] = [];
  const visit = (e: XMLElement): void => {
    if (e.name === name) out.push(e);
    e.children.forEach(visit);
  };
  visit(root);
  return out;
}
