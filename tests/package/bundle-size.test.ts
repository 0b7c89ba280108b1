/**
 * What md3-toon costs a web app: tiny apps built with Vite against the installed package
 * (tests/package/packed.ts), their gzipped sizes printed and held to budgets:
 *
 * - `import { parseMD3 } from 'md3-toon'` adds at most 12 kB gzipped to an empty app, and no
 *   three.js;
 * - the three.js layer for one cel model (MD3Loader, the cel material, WebGLRenderer) brings no
 *   three.js code that an app drawing a mesh with a ShaderMaterial lacks, except the loading
 *   classes MD3Loader fetches with ({@link MODEL_THREE_EXTRAS}): the three.js exports each build
 *   keeps are compared (the bundler's `renderedExports`), and no other three.js file comes in;
 * - the standalone `md3-viewer.js`, three.js inside, stays under
 *   {@link STANDALONE_GZIP_BUDGET}: the module itself as packed, what a page loads before it
 *   shows a cel model; sketch mode (its materials, CPU cut and stroke textures), its WebAssembly
 *   kernel and the SVG export are chunks beside it, imported on first use (their sizes
 *   printed), and stay so in an app's bundle.
 *
 * And package.json's `sideEffects` is true to the modules: importing the bundler entries in
 * Node adds no global and defines no element; importing `md3-viewer.js` defines `<md3-viewer>`.
 */
import { mkdirSync, readdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { gzipSync } from 'node:zlib';
import { build, type Rollup } from 'vite';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { installPacked, run } from './packed.js';

/** The format library's budget over an empty app, gzipped (level 9, as bench/element.ts). */
const PARSE_GZIP_BUDGET = 12_000;
/**
 * The standalone module's ceiling, gzipped (issue 17): the module itself, what a page loads
 * before its first picture, without the chunks it imports on first use, which a page showing a
 * cel model never loads: sketch mode (its materials, the CPU cut in JavaScript, the generated
 * stroke textures: about 11 kB gzipped, loaded when sketch mode is first asked for), its
 * WebAssembly kernel (loaded with it), and the SVG export of `toSVG()`.
 */
const STANDALONE_GZIP_BUDGET = 200_000;
/** The chunks beside the standalone module, by the name they are built with. */
const STANDALONE_CHUNKS = ['md3-viewer-outline-svg', 'md3-viewer-sketch', 'md3-viewer-wasm'];
/** three.js exports a cel model brings that the baseline lacks: MD3Loader fetches with FileLoader. */
const MODEL_THREE_EXTRAS = ['Cache', 'FileLoader'];
/** The bundler entries, which define nothing: each layer's, and everything (`md3-toon/browser`). */
const ENTRIES = ['md3-toon/formats', 'md3-toon/three', 'md3-toon/element', 'md3-toon/browser'];

interface Built {
  /** Bytes of every chunk, minified as Vite builds apps. */
  bytes: number;
  gzip: number;
  /** Each chunk's name, whether it is the entry, its bytes and gzipped size, its module ids. */
  chunks: { name: string; entry: boolean; bytes: number; gzip: number; modules: string[] }[];
  /** Rendered module ids (paths below node_modules/ when there), with their bytes and exports. */
  modules: Map<string, { bytes: number; exports: string[] }>;
}

let dir = '';
let app = '';

beforeAll(async () => {
  ({ dir, app } = await installPacked('md3-toon-bundle-'));
}, 300_000);

afterAll(() => {
  if (dir) rmSync(dir, { recursive: true, force: true });
});

/** Builds `source` as the entry of an app in the installed project, as Vite builds for production. */
async function buildApp(name: string, source: string): Promise<Built> {
  const root = join(app, name);
  mkdirSync(root, { recursive: true });
  writeFileSync(join(root, 'main.js'), source);
  const result = await build({
    root,
    configFile: false,
    logLevel: 'silent',
    build: { write: false, rollupOptions: { input: join(root, 'main.js') } },
  });
  const outputs = (Array.isArray(result) ? result : [result]) as Rollup.RollupOutput[];
  const built: Built = { bytes: 0, gzip: 0, chunks: [], modules: new Map() };
  for (const file of outputs.flatMap((o) => o.output)) {
    if (file.type !== 'chunk') continue;
    const bytes = Buffer.byteLength(file.code);
    const gzip = gzipSync(file.code, { level: 9 }).length;
    built.bytes += bytes;
    built.gzip += gzip;
    const ids: string[] = [];
    for (const [id, m] of Object.entries(file.modules)) {
      if (m.renderedLength === 0) continue;
      const short = id.includes('/node_modules/')
        ? id.slice(id.lastIndexOf('/node_modules/') + 14)
        : id;
      ids.push(short);
      built.modules.set(short, { bytes: m.renderedLength, exports: [...m.renderedExports] });
    }
    built.chunks.push({ name: file.fileName, entry: file.isEntry, bytes, gzip, modules: ids });
  }
  return built;
}

const kB = (n: number) => `${(n / 1000).toFixed(1)} kB`;
const three = (b: Built) => [...b.modules.keys()].filter((id) => id.startsWith('three/'));
const threeExports = (b: Built) =>
  new Set(three(b).flatMap((id) => b.modules.get(id)!.exports.map((e) => `${id}:${e}`)));
const threeBytes = (b: Built) => three(b).reduce((sum, id) => sum + b.modules.get(id)!.bytes, 0);

describe('a Vite app that uses md3-toon', () => {
  it('pays at most 12 kB gzipped for parseMD3 from md3-toon, without three.js', async () => {
    const empty = await buildApp('empty', "document.title = 'app';\n");
    const parse = await buildApp(
      'parse',
      "import { parseMD3 } from 'md3-toon';\ndocument.title = String(parseMD3(new Uint8Array(0)));\n",
    );
    const added = parse.gzip - empty.gzip;
    console.log(
      `parseMD3 from md3-toon: ${kB(parse.bytes - empty.bytes)} (${kB(added)} gzipped) over an empty app`,
    );
    expect(three(parse)).toEqual([]);
    expect([...parse.modules.keys()].some((id) => id.startsWith('md3-toon/'))).toBe(true);
    expect(added).toBeLessThanOrEqual(PARSE_GZIP_BUDGET);
  });

  it('gets no three.js code for one cel model that the model does not use', async () => {
    // What a cel model is made of in three.js: a mesh with a ShaderMaterial, a ramp DataTexture,
    // drawn by a WebGLRenderer.
    const baseline = await buildApp(
      'three-baseline',
      [
        "import { BufferAttribute, BufferGeometry, DataTexture, Group, Mesh, PerspectiveCamera, Scene, ShaderMaterial, WebGLRenderer } from 'three';",
        'const geometry = new BufferGeometry();',
        "geometry.setAttribute('position', new BufferAttribute(new Float32Array(9), 3));",
        'const ramp = new DataTexture(new Uint8Array(8), 2, 1);',
        'const group = new Group();',
        'group.add(new Mesh(geometry, new ShaderMaterial({ uniforms: { ramp: { value: ramp } } })));',
        'const scene = new Scene();',
        'scene.add(group);',
        'new WebGLRenderer().render(scene, new PerspectiveCamera());',
        '',
      ].join('\n'),
    );
    const model = await buildApp(
      'three-model',
      [
        "import { PerspectiveCamera, Scene, WebGLRenderer } from 'three';",
        "import { createCelMaterial, MD3Loader } from 'md3-toon/three';",
        'const scene = new Scene();',
        "new MD3Loader().load('lower.md3', (model) => {",
        '  scene.add(model);',
        '  new WebGLRenderer().render(scene, new PerspectiveCamera());',
        '});',
        'document.title = String(createCelMaterial);',
        '',
      ].join('\n'),
    );
    const base = threeExports(baseline);
    const extra = [...threeExports(model)].filter((e) => !base.has(e)).map((e) => e.split(':')[1]);
    console.log(
      `one cel model (md3-toon/three): ${kB(model.bytes)} (${kB(model.gzip)} gzipped); three.js in it ${kB(threeBytes(model))} against ${kB(threeBytes(baseline))} in the baseline (${kB(baseline.bytes)}, ${kB(baseline.gzip)} gzipped); three.js exports beyond the baseline: ${extra.sort().join(', ') || 'none'}`,
    );
    expect(three(model).filter((id) => !three(baseline).includes(id))).toEqual([]);
    expect(extra.filter((e) => !MODEL_THREE_EXTRAS.includes(e))).toEqual([]);
  });

  it(`keeps the standalone md3-viewer.js, three.js inside, under ${kB(STANDALONE_GZIP_BUDGET)} gzipped`, async () => {
    // As packed: the module, and its chunks beside it.
    const dist = join(app, 'node_modules', 'md3-toon', 'dist');
    const gzipOf = (name: string) => gzipSync(readFileSync(join(dist, name)), { level: 9 }).length;
    const own = gzipOf('md3-viewer.js');
    const chunks = readdirSync(dist).filter((n) => /^md3-viewer-.+\.js$/.test(n));
    console.log(
      `standalone md3-viewer.js: ${kB(own)} gzipped; on first use: ${chunks.map((n) => `${n} ${kB(gzipOf(n))}`).join(', ')}`,
    );
    // (A chunk's hash may hold a '-'.)
    const named = (n: string) =>
      STANDALONE_CHUNKS.find((name) => new RegExp(`^${name}-[\\w-]+\\.js$`).test(n));
    expect(chunks.map(named).sort()).toEqual(STANDALONE_CHUNKS);
    expect(own).toBeLessThan(STANDALONE_GZIP_BUDGET);
    // As an app's bundler builds it (minified again, a little larger: printed, not held to
    // the budget): sketch mode, its kernel and the SVG export still in chunks of their own.
    const standalone = await buildApp('standalone', "import 'md3-toon/md3-viewer.js';\n");
    const entry = standalone.chunks.filter((c) => c.entry);
    const lazy = standalone.chunks.filter((c) => !c.entry);
    console.log(
      `standalone md3-viewer.js in an app: ${entry.map((c) => `${kB(c.bytes)} (${kB(c.gzip)} gzipped)`).join(', ')}; on first use: ${lazy.map((c) => `${kB(c.bytes)} (${kB(c.gzip)} gzipped)`).join(', ')}`,
    );
    expect(entry).toHaveLength(1);
    expect(entry[0].modules).toContain('md3-toon/dist/md3-viewer.js');
    expect(lazy.map((c) => c.modules).sort()).toEqual(
      STANDALONE_CHUNKS.map((name) => [expect.stringMatching(`^md3-toon/dist/${name}-`)]),
    );
  });

  it('changes nothing on import but for md3-viewer.js, which defines the element', async () => {
    // package.json's `sideEffects` lets bundlers drop any module but the standalone one whose
    // exports an app does not use: importing the others must change no global state.
    const script = [
      'const defined = [];',
      'globalThis.customElements = { get: () => undefined, define: (name) => defined.push(name) };',
      'const before = new Set(Object.getOwnPropertyNames(globalThis));',
      `for (const entry of ${JSON.stringify(ENTRIES)}) await import(entry);`,
      'const added = Object.getOwnPropertyNames(globalThis).filter((n) => !before.has(n));',
      'const entries = { added, defined: [...defined] };',
      "await import('md3-toon/md3-viewer.js');",
      'console.log(JSON.stringify({ entries, standalone: defined }));',
    ].join('\n');
    const r = await run('node', ['--input-type=module', '-e', script], app);
    expect(r.stderr).toBe('');
    expect(JSON.parse(r.stdout)).toEqual({
      entries: { added: [], defined: [] },
      standalone: ['md3-viewer'],
    });
  });
});
