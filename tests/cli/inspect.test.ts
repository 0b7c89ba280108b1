import { mkdirSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { zipSync } from 'fflate';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import {
  formatSummary,
  groupLODs,
  type ModelSummary,
  summarizeModel,
} from '../../src/cli/inspect.js';
import { EXIT_INPUT, EXIT_OK, EXIT_USAGE, splitTarget } from '../../src/cli/main.js';
import { SURFACE } from '../../src/formats/md3/constants.js';
import { writeMD3 } from '../../src/formats/md3/write.js';
import { type Run, run } from '../utils/cli.js';
import { layout, makeBytes, makeModel, setI32 } from '../utils/md3-fixtures.js';

function jsonLines(stdout: string): ModelSummary[] {
  expect(stdout.endsWith('\n')).toBe(true);
  return stdout
    .trimEnd()
    .split('\n')
    .map((line) => JSON.parse(line) as ModelSummary);
}

/** One line of stderr, "md3-toon: LABEL: ...", with nothing on stdout. */
function expectOneError(r: Run, code: number, pattern: RegExp): void {
  expect(r.code).toBe(code);
  expect(r.stdout).toBe('');
  expect(r.stderr.endsWith('\n')).toBe(true);
  expect(r.stderr.trimEnd().split('\n')).toHaveLength(1);
  expect(r.stderr).toMatch(pattern);
}

let dir: string;
const bytes = makeBytes(2);
/** Surface 0's triangle 3, first index, set to 900. */
function badTriangleBytes(): Uint8Array {
  const at = layout(bytes).surfaces[0];
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const ofsTriangles = view.getInt32(at + SURFACE.ofsTriangles, true);
  return setI32(bytes, at + ofsTriangles + 3 * 12, 900);
}

function path(name: string): string {
  return join(dir, name);
}

beforeAll(() => {
  dir = mkdtempSync(join(tmpdir(), 'md3-toon-cli-'));
  writeFileSync(path('box.md3'), bytes);
  mkdirSync(path('no-player'));
  writeFileSync(path('no-player/readme.txt'), 'nothing here\n');
  writeFileSync(path('truncated.md3'), bytes.subarray(0, bytes.length - 100));
  writeFileSync(path('bad-index.md3'), badTriangleBytes());
  writeFileSync(path('notes.txt'), 'not a model\n'.repeat(20));
  writeFileSync(path('we:ird.md3'), bytes);
  writeFileSync(path('garbage.pk3'), 'this is no zip file');
  const lod = writeMD3(makeModel(3));
  writeFileSync(
    path('pack.pk3'),
    zipSync({
      'Models/Test/Zeta.md3': bytes,
      'models/test/box.md3': bytes,
      'models/test/box_1.md3': lod,
      'models/test/broken.md3': bytes.subarray(0, 50),
      'models/test/readme.txt': new TextEncoder().encode('hello'),
    }),
  );
  writeFileSync(path('empty.pk3'), zipSync({ 'readme.txt': new Uint8Array([1]) }));
});

afterAll(() => {
  rmSync(dir, { recursive: true, force: true });
});

describe('md3-toon inspect, one .md3', () => {
  it('prints one JSON line with the model facts', async () => {
    const r = await run('inspect', path('box.md3'), '--json');
    expect(r.code).toBe(EXIT_OK);
    expect(r.stderr).toBe('');
    const docs = jsonLines(r.stdout);
    expect(docs).toHaveLength(1);
    const [doc] = docs;
    expect(doc.file).toBe(path('box.md3'));
    expect(doc.name).toBe('models/test/box.md3');
    expect(doc.frames).toBe(2);
    expect(doc.tags).toEqual(['tag_a', 'tag_b']);
    expect(doc.surfaces).toEqual([
      { name: 'box_a', shaders: ['models/test/box_a.tga'], vertices: 8, triangles: 12, frames: 2 },
      { name: 'box_b', shaders: ['models/test/box_b.tga'], vertices: 8, triangles: 12, frames: 2 },
    ]);
    expect(doc.bounds).toEqual({ min: [-4, -4, -4], max: [4, 4, 4] });
    expect(doc.diagnostics).toEqual([]);
  });

  it('adds the first N vertices of frame 0 with --vertices', async () => {
    const r = await run('inspect', '--vertices', '2', path('box.md3'), '--json');
    expect(r.code).toBe(EXIT_OK);
    const [doc] = jsonLines(r.stdout);
    const model = makeModel(2);
    doc.surfaces.forEach((s, i) => {
      const source = model.surfaces[i];
      expect(s.firstVertices).toHaveLength(2);
      s.firstVertices?.forEach((v, j) => {
        expect(v.position).toEqual(Array.from(source.positions.subarray(j * 3, j * 3 + 3)));
        expect(v.normal).toEqual(Array.from(source.normals.subarray(j * 3, j * 3 + 3)));
        expect(v.st).toEqual(Array.from(source.st.subarray(j * 2, j * 2 + 2)));
      });
    });
    expect(doc.surfaces[0].firstVertices?.[0].position).toEqual([-4, -4, -4]);
  });

  it('lists at most the vertices a surface has', async () => {
    const r = await run('inspect', path('box.md3'), '--json', '--vertices=100');
    expect(jsonLines(r.stdout)[0].surfaces[0].firstVertices).toHaveLength(8);
  });

  it('prints a readable summary without --json', async () => {
    const r = await run('inspect', path('box.md3'), '--vertices', '1');
    expect(r.code).toBe(EXIT_OK);
    expect(r.stdout).toContain(path('box.md3'));
    expect(r.stdout).toMatch(/frames\s+2/);
    expect(r.stdout).toMatch(/tags\s+tag_a, tag_b/);
    expect(r.stdout).toContain('min (-4, -4, -4) max (4, 4, 4)');
    expect(r.stdout).toContain('0 "box_a": 8 vertices, 12 triangles, 2 frames');
    expect(r.stdout).toContain('models/test/box_b.tga');
    expect(r.stdout).toContain('vertex 0   position (-4, -4, -4)');
    expect(r.stdout).toMatch(/diagnostics\s+\(none\)/);
  });

  it('takes a path containing ":" whole when it exists', async () => {
    const r = await run('inspect', path('we:ird.md3'), '--json');
    expect(r.code).toBe(EXIT_OK);
    expect(jsonLines(r.stdout)[0].file).toBe(path('we:ird.md3'));
  });
});

describe('md3-toon inspect, bad input', () => {
  it('reports a truncated file in one line, exit 1', async () => {
    const r = await run('inspect', path('truncated.md3'), '--json');
    expectOneError(
      r,
      EXIT_INPUT,
      /^md3-toon: .*truncated\.md3: header: ofsEnd .*\(offset 0x68\)\n$/,
    );
  });

  it('names the surface of a bad triangle index', async () => {
    const r = await run('inspect', path('bad-index.md3'));
    expectOneError(
      r,
      EXIT_INPUT,
      /bad-index\.md3: surface 0 "box_a": triangle 3 has index 900, numVerts is 8 \(offset 0x[0-9a-f]+\)$/m,
    );
  });

  it.each([
    ['a missing file', 'missing.md3', /missing\.md3: no such file$/m],
    ['a missing archive', 'missing.pk3:x.md3', /missing\.pk3:x\.md3: no such file$/m],
    ['a file that is not an md3', 'notes.txt', /notes\.txt: header: ident is 6e 6f 74 20/],
    [
      'a folder that is no player',
      'no-player',
      /no player ".*" \(models\/players\/NAME\/ with lower, upper and head\.md3\)/,
    ],
    ['a file named .pk3 that is no zip', 'garbage.pk3', /garbage\.pk3: pk3: /],
    ['an archive without models', 'empty.pk3', /empty\.pk3: the archive holds no \.md3 files$/m],
    ['a missing member', 'pack.pk3:models/test/nope.md3', /no file "models\/test\/nope\.md3"/],
    ['a broken member', 'pack.pk3:models/test/broken.md3', /broken\.md3: header/],
  ])('reports %s in one line, exit 1', async (_, name, pattern) => {
    expectOneError(await run('inspect', '--json', path(name)), EXIT_INPUT, pattern);
  });
});

describe('md3-toon inspect, .pk3', () => {
  it('prints the good models in path order and reports the broken one, exit 1', async () => {
    const r = await run('inspect', path('pack.pk3'), '--json');
    expect(r.code).toBe(EXIT_INPUT);
    const docs = jsonLines(r.stdout);
    expect(docs.map((d) => d.file)).toEqual([
      `${path('pack.pk3')}:models/test/box.md3`,
      `${path('pack.pk3')}:models/test/box_1.md3`,
      `${path('pack.pk3')}:Models/Test/Zeta.md3`,
    ]);
    expect(docs.map((d) => d.frames)).toEqual([2, 3, 2]);
    const lines = r.stderr.trimEnd().split('\n');
    expect(lines).toHaveLength(1);
    expect(lines[0]).toMatch(/pack\.pk3:models\/test\/broken\.md3: header: /);
  });

  it('attaches LOD findings to the base model only', async () => {
    const docs = jsonLines((await run('inspect', path('pack.pk3'), '--json')).stdout);
    expect(docs[0].diagnostics).toContainEqual(
      expect.objectContaining({ code: 'LOD_FRAME_COUNT' }),
    );
    expect(docs[1].diagnostics).toEqual([]);
    expect(docs[2].diagnostics).toEqual([]);
  });

  it('inspects one member, case-insensitively and with backslashes', async () => {
    const r = await run('inspect', `${path('pack.pk3')}:MODELS\\test\\ZETA.MD3`, '--json');
    expect(r.code).toBe(EXIT_OK);
    expect(r.stderr).toBe('');
    const docs = jsonLines(r.stdout);
    expect(docs).toHaveLength(1);
    expect(docs[0].file).toBe(`${path('pack.pk3')}:Models/Test/Zeta.md3`);
  });

  it('keeps LOD findings when inspecting a base member alone', async () => {
    const r = await run('inspect', `${path('pack.pk3')}:models/test/box.md3`, '--json');
    const [doc] = jsonLines(r.stdout);
    expect(doc.diagnostics.map((d) => d.code)).toEqual(['LOD_FRAME_COUNT']);
  });

  it('separates human summaries with a blank line', async () => {
    const r = await run('inspect', path('pack.pk3'));
    expect(r.stdout.split('\n\n')).toHaveLength(3);
    expect(r.stdout).toContain('warning LOD_FRAME_COUNT: LOD 1: 3 frames');
  });
});

describe('md3-toon usage', () => {
  it.each([['--help'], ['help'], ['-h'], ['inspect', '--help']])(
    '%s prints usage',
    async (...argv) => {
      const r = await run(...argv);
      expect(r.code).toBe(EXIT_OK);
      expect(r.stdout).toMatch(/^Usage: md3-toon/);
      expect(r.stdout).toContain('--vertices N');
      expect(r.stderr).toBe('');
    },
  );

  it.each([
    [[], /no command given/],
    [['frob'], /unknown command "frob"/],
    [['inspect'], /no file given/],
    [['inspect', 'x.md3', '--vertices', 'two'], /--vertices wants a whole number/],
    [['inspect', 'x.md3', '--vertices'], /--vertices/],
    [['inspect', 'x.md3', '--frob'], /unknown option '--frob'/],
  ])('%j is a usage error, exit 2', async (argv, pattern) => {
    const r = await run(...argv);
    expectOneError(r, EXIT_USAGE, pattern);
    expect(r.stderr).toContain('(see md3-toon --help)');
  });
});

describe('splitTarget', () => {
  const files =
    (...names: string[]) =>
    (p: string) =>
      names.includes(p);

  it('splits at the colon after an existing .pk3', () => {
    expect(splitTarget('pak2.pk3:models/a.md3', files('pak2.pk3'))).toEqual({
      kind: 'member',
      archive: 'pak2.pk3',
      member: 'models/a.md3',
    });
  });

  it('keeps Windows drive letters', () => {
    expect(splitTarget('C:\\q3\\PAK0.PK3:models\\a.md3', files('C:\\q3\\PAK0.PK3'))).toEqual({
      kind: 'member',
      archive: 'C:\\q3\\PAK0.PK3',
      member: 'models\\a.md3',
    });
    expect(splitTarget('C:\\q3\\a.md3', files('C:\\q3\\a.md3'))).toEqual({
      kind: 'file',
      path: 'C:\\q3\\a.md3',
    });
  });

  it('prefers an existing whole path, and does not split without an archive', () => {
    expect(splitTarget('x.pk3:y.md3', files('x.pk3:y.md3', 'x.pk3'))).toEqual({
      kind: 'file',
      path: 'x.pk3:y.md3',
    });
    expect(splitTarget('a:b.md3', files())).toEqual({ kind: 'file', path: 'a:b.md3' });
    expect(splitTarget('x.pk3:', files('x.pk3'))).toEqual({ kind: 'file', path: 'x.pk3' });
  });

  it('splits at the colon after an existing folder, a game folder', () => {
    const folders = files('C:\\oa\\baseoa', 'baseoa');
    expect(splitTarget('baseoa:models/players/sarge', files(), folders)).toEqual({
      kind: 'member',
      archive: 'baseoa',
      member: 'models/players/sarge',
    });
    expect(splitTarget('C:\\oa\\baseoa:models\\a.md3', files(), folders)).toEqual({
      kind: 'member',
      archive: 'C:\\oa\\baseoa',
      member: 'models\\a.md3',
    });
    expect(splitTarget('baseoa', files(), folders)).toEqual({ kind: 'file', path: 'baseoa' });
    expect(splitTarget('other:x.md3', files(), folders)).toEqual({
      kind: 'file',
      path: 'other:x.md3',
    });
  });
});

describe('groupLODs', () => {
  it('groups NAME_N.md3 under NAME.md3 in LOD order', () => {
    expect(groupLODs(['a/x_2.md3', 'a/x.md3', 'a/x_1.md3', 'a/y_1.md3', 'a/z.md3'])).toEqual([
      { base: 'a/x.md3', lods: ['a/x_1.md3', 'a/x_2.md3'] },
      { base: 'a/y_1.md3', lods: [] },
      { base: 'a/z.md3', lods: [] },
    ]);
  });
});

describe('summarizeModel', () => {
  it('writes non-finite bounds as null in JSON and as NaN for people', () => {
    const model = makeModel(1);
    model.frames[0].min = [Number.NaN, 0, 0];
    const summary = summarizeModel('x.md3', model);
    expect(JSON.parse(JSON.stringify(summary)).bounds.min).toEqual([null, 0, 0]);
    expect(formatSummary(summary)).toContain('min (NaN, 0, 0)');
    expect(summary.diagnostics.map((d) => d.code)).toContain('NON_FINITE');
  });
});
