/**
 * The house's floors, from the imports of src/: bytes (formats) -> pure maths (toon, geometry)
 * -> three.js (three) -> the shared view (view) -> its faces (app, element, cli). A face
 * imports the view, never another face; nothing below a floor imports it.
 */
import { readdirSync, readFileSync } from 'node:fs';
import { dirname, join, relative, resolve } from 'node:path';
import { describe, expect, it } from 'vitest';

const SRC = resolve(import.meta.dirname, '../../src');

function files(dir: string): string[] {
  return readdirSync(dir, { withFileTypes: true }).flatMap((e) =>
    e.isDirectory() ? files(join(dir, e.name)) : /\.ts$/.test(e.name) ? [join(dir, e.name)] : [],
  );
}

/** Every relative import of a file: the folder of src/ it lands in ('' for src/*.ts). */
function imports(file: string): { spec: string; folder: string }[] {
  const text = readFileSync(file, 'utf8');
  const out: { spec: string; folder: string }[] = [];
  for (const m of text.matchAll(/(?:from|import)\s*\(?\s*'(\.{1,2}\/[^']+)'/g)) {
    const target = relative(SRC, resolve(dirname(file), m[1].replace(/\?raw$/, '')));
    const folder = target.startsWith('..') ? '(outside)' : target.split('/')[0];
    out.push({ spec: m[1], folder: target.includes('/') || target.startsWith('..') ? folder : '' });
  }
  return out;
}

/** What each folder may import, besides itself. */
const MAY_IMPORT: Record<string, readonly string[]> = {
  formats: [],
  toon: [],
  geometry: ['formats', 'toon'],
  wasm: [],
  three: ['formats', 'toon', 'geometry', '(outside)'],
  view: ['formats', 'toon', 'geometry', 'three'],
  app: ['formats', 'toon', 'geometry', 'three', 'view'],
  element: ['formats', 'toon', 'geometry', 'three', 'view'],
  cli: ['formats', 'toon', 'geometry', 'three', 'view'],
};

describe('the layers of src/', () => {
  const all = files(SRC);

  it('finds the files and their imports', () => {
    expect(all.length).toBeGreaterThan(50);
    expect(imports(join(SRC, 'view/stage.ts')).some((i) => i.folder === 'three')).toBe(true);
  });

  it('has no file outside src/app/ that imports from it', () => {
    const offenders = all
      .filter((f) => !relative(SRC, f).startsWith('app/'))
      .flatMap((f) =>
        imports(f)
          .filter((i) => i.folder === 'app')
          .map((i) => `${relative(SRC, f)} imports ${i.spec}`),
      );
    expect(offenders).toEqual([]);
  });

  it('has no import running up a floor or across to another face', () => {
    const offenders: string[] = [];
    for (const f of all) {
      const from = relative(SRC, f).split('/');
      if (from.length === 1) continue; // the package entries (index.ts, browser.ts)
      const allowed = MAY_IMPORT[from[0]];
      expect(allowed, `a rule for src/${from[0]}/`).toBeDefined();
      for (const i of imports(f)) {
        if (i.folder !== from[0] && !allowed.includes(i.folder)) {
          offenders.push(`${from.join('/')} imports ${i.spec}`);
        }
      }
    }
    expect(offenders).toEqual([]);
  });
});
