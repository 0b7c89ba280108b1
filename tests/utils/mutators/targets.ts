/**
 * One fuzz target per reader: how a case's input is made (a corpus file and its format's
 * mutators) and what is done with it. A reader may refuse an input only with an MD3ToonError;
 * an input it accepts goes on through everything downstream: a model through diagnostics, the
 * writer (and a re-read of what it wrote), welding, edges, creases, normals and tag
 * interpolation; an archive through listing and reading every entry, each read entry through
 * its own reader, and the archive mounted and catalogued; images through the header, decoder and dimension readers; text through the
 * lookups built on it. Anything else thrown, or a broken invariant, is a failure.
 */
import {
  ANIMATION_NAMES,
  frameForTime,
  parseAnimationCfg,
} from '../../../src/formats/animation-cfg.js';
import { catalogue, defaultPick } from '../../../src/formats/catalogue.js';
import { MD3ToonError } from '../../../src/formats/error.js';
import {
  checkImageSize,
  type ImageLimits,
  imageDimensions,
  imageKind,
  sniffImage,
} from '../../../src/formats/image.js';
import {
  indicesToCCW,
  positionsToYUp,
  stToUV,
  tagMatrixYUp,
} from '../../../src/formats/md3/coords.js';
import { diagnoseLODs, diagnoseMD3 } from '../../../src/formats/md3/diagnostics.js';
import { parseMD3 } from '../../../src/formats/md3/read.js';
import type { MD3Model } from '../../../src/formats/md3/types.js';
import { writeMD3 } from '../../../src/formats/md3/write.js';
import { PK3Archive, type PK3Options } from '../../../src/formats/pk3.js';
import {
  buildShaderLibrary,
  parseShaderScript,
  surfaceMaterial,
} from '../../../src/formats/shader-script/index.js';
import {
  normalizeSurfaceName,
  parseSkin,
  parseSkinFileName,
  skinShaderFor,
} from '../../../src/formats/skin.js';
import { decodeTGA, readTGAHeader } from '../../../src/formats/tga.js';
import { VirtualFS } from '../../../src/formats/vfs.js';
import { buildEdges, creaseEdges, NO_FACE } from '../../../src/geometry/edges.js';
import { computeNormals, faceNormals } from '../../../src/geometry/normals.js';
import { lerpTag, tagFrameCount, tagIndex, tagMatrix4 } from '../../../src/geometry/tags.js';
import { weldSurface } from '../../../src/geometry/weld.js';
import type { Random } from '../fuzz.js';
import type { Log } from './bytes.js';
import type { Corpus } from './corpus.js';
import { mutateJPEG, mutatePNG, mutateTGA } from './images.js';
import { mutateMD3 } from './md3.js';
import { ANIMATION_WORDS, mutateText, SHADER_WORDS, SKIN_WORDS } from './text.js';
import { mutateZip } from './zip.js';

/** What an exercise reports as it goes. */
export interface Context {
  /** The step under way, named in a failure and in the outcome of a refusal after the parse. */
  stage: string;
  /** Counts something worth reporting (entries read, models the writer refused). */
  note(key: string): void;
}

export interface Target {
  readonly name: string;
  /** The corpus files as inputs, unmutated: each must be accepted. */
  seeds(corpus: Corpus): Uint8Array[];
  /** The input of one case, its mutations described in `log`. */
  generate(corpus: Corpus, r: Random, log: Log): Uint8Array;
  /** Reads the input and everything downstream; throws on refusal or failure. */
  exercise(input: Uint8Array, ctx: Context): void;
}

/** An invariant that does not hold: always a failure. */
export class InvariantError extends Error {
  override readonly name = 'InvariantError';
}

function check(condition: boolean, message: string): asserts condition {
  if (!condition) throw new InvariantError(message);
}

const utf8 = new TextEncoder();
const utf8Decoder = new TextDecoder();

/** Runs `fn` for a nested input; a refusal there is noted, anything else goes up as a failure. */
function nested(ctx: Context, label: string, fn: (ctx: Context) => void): void {
  const inner: Context = {
    stage: 'parse',
    note: (key) => ctx.note(`${label} ${key}`),
  };
  try {
    fn(inner);
    ctx.note(`${label} accepted`);
  } catch (e) {
    if (!(e instanceof MD3ToonError)) {
      ctx.stage = `${label} ${inner.stage}`;
      throw e;
    }
    ctx.note(`${label} ${inner.stage === 'parse' ? '' : `${inner.stage}:`}${e.name}:${e.code}`);
  }
}

// ---------------------------------------------------------------------------------------- MD3

function sameBytes(a: Uint8Array, b: Uint8Array): boolean {
  if (a.length !== b.length) return false;
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) return false;
  return true;
}

function exerciseGeometry(model: MD3Model, ctx: Context): void {
  for (const [index, s] of model.surfaces.entries()) {
    const label = `surface ${index}`;
    ctx.stage = 'weld';
    const weld = weldSurface(s);
    check(
      weld.remap.length === s.numVerts,
      `${label}: weld remap has ${weld.remap.length} entries`,
    );
    for (let v = 0; v < s.numVerts; v++) {
      check(weld.remap[v] < weld.count, `${label}: weld remap[${v}] out of range`);
    }
    ctx.stage = 'edges';
    const edges = buildEdges(s, weld);
    const faces = s.indices.length / 3;
    for (let e = 0; e < edges.count; e++) {
      check(
        edges.a[e] < edges.b[e] && edges.b[e] < weld.count,
        `${label}: edge ${e} joins ${edges.a[e]} and ${edges.b[e]}`,
      );
      check(
        edges.faceA[e] >= 0 && edges.faceA[e] < faces,
        `${label}: edge ${e} faceA out of range`,
      );
      check(
        edges.faceB[e] === NO_FACE || (edges.faceB[e] >= 0 && edges.faceB[e] < faces),
        `${label}: edge ${e} faceB out of range`,
      );
    }
    creaseEdges(edges, s, 0, 60);
    creaseEdges(edges, s, s.numFrames - 1, 0);
    ctx.stage = 'normals';
    faceNormals(s, s.numFrames - 1);
    const normals = computeNormals(s, weld);
    for (let i = 0; i < normals.length; i += 3) {
      const length = Math.hypot(normals[i], normals[i + 1], normals[i + 2]);
      check(Math.abs(length - 1) < 1e-3, `${label}: normal ${i / 3} has length ${length}`);
    }
    ctx.stage = 'coords';
    positionsToYUp(s.positions);
    indicesToCCW(s.indices);
    stToUV(s.st);
  }
  ctx.stage = 'tags';
  const { tags } = model;
  const frames = tagFrameCount(tags);
  check(
    tags.names.length === 0 || frames === model.frames.length,
    `tags cover ${frames} frames, the model has ${model.frames.length}`,
  );
  for (let t = 0; t < tags.names.length; t++) {
    const first = tagIndex(tags, tags.names[t]);
    check(first >= 0 && first <= t, `tagIndex of tag ${t} is ${first}`);
    const o = lerpTag(tags, t, 0, frames - 1, 0.5);
    lerpTag(tags, t, frames - 1, frames - 1, 1, o);
    tagMatrix4(o.origin, o.axis);
    tagMatrixYUp(tags.origins, tags.axes, t);
  }
}

function exerciseMD3(input: Uint8Array, ctx: Context): void {
  const model = parseMD3(input, { file: 'fuzz.md3' });
  ctx.stage = 'diagnose';
  diagnoseMD3(model);
  diagnoseLODs(model, [model]);
  ctx.stage = 'write';
  let written: Uint8Array | undefined;
  try {
    written = writeMD3(model);
  } catch (e) {
    // The writer may refuse a model the reader took (its checks are its own): noted, not fatal.
    if (!(e instanceof MD3ToonError)) throw e;
    ctx.note(`write refused ${e.name}:${e.code}`);
  }
  if (written !== undefined) {
    ctx.stage = 'reparse';
    const again = parseMD3(written);
    check(
      again.frames.length === model.frames.length &&
        again.surfaces.length === model.surfaces.length &&
        again.tags.names.length === model.tags.names.length,
      'the written model re-reads with other counts',
    );
    ctx.stage = 'rewrite';
    check(sameBytes(writeMD3(again), written), 'writing the re-read model gives other bytes');
  }
  exerciseGeometry(model, ctx);
}

// ---------------------------------------------------------------------------------------- PK3

const PK3_LIMITS: PK3Options = {
  maxEntrySize: 1024 * 1024,
  maxTotalInflated: 4 * 1024 * 1024,
  maxEntries: 4096,
};

const TEXT_READERS: Record<string, (text: string, ctx: Context) => void> = {
  skin: (text) => exerciseSkin(text),
  cfg: (text) => exerciseAnimation(text),
  shader: (text) => exerciseShader(text),
};

function exercisePK3(input: Uint8Array, ctx: Context): void {
  const archive = PK3Archive.open(input, PK3_LIMITS);
  ctx.stage = 'list';
  const files = archive.list();
  archive.list('.md3');
  for (const entry of archive.entries) {
    ctx.stage = 'lookup';
    check(archive.has(entry.path), `entry "${entry.name}" is not found by its own path`);
    ctx.stage = 'read';
    const ext = entry.path.slice(entry.path.lastIndexOf('.') + 1);
    let data: Uint8Array;
    try {
      data = archive.read(entry);
    } catch (e) {
      if (!(e instanceof MD3ToonError)) throw e;
      ctx.note(`entry ${e.name}:${e.code}`);
      continue;
    }
    ctx.note('entry read');
    check(
      data.length === entry.size,
      `entry "${entry.name}" read ${data.length} of ${entry.size} bytes`,
    );
    if (!files.includes(entry)) continue;
    const text = TEXT_READERS[ext];
    if (text !== undefined) {
      const s = archive.readText(entry);
      nested(ctx, ext, (inner) => text(s, inner));
    } else if (ext === 'md3') nested(ctx, ext, (inner) => exerciseMD3(data, inner));
    else if (ext === 'tga') nested(ctx, ext, (inner) => exerciseTGA(data, inner));
  }
  ctx.stage = 'catalogue';
  const vfs = new VirtualFS();
  vfs.addPK3(input, 'fuzz.pk3', PK3_LIMITS);
  const found = catalogue(vfs);
  defaultPick(found);
  if (found.players.length > 0) ctx.note('catalogue player');
}

// ------------------------------------------------------------------------------------- images

const IMAGE_LIMITS: ImageLimits = { maxWidth: 8192, maxHeight: 8192, maxPixels: 1 << 20 };

function exerciseTGA(input: Uint8Array, ctx: Context): void {
  const header = readTGAHeader(input, 'fuzz.tga');
  const image = decodeTGA(input, 'fuzz.tga', IMAGE_LIMITS);
  ctx.stage = 'check';
  check(
    image.width === header.width && image.height === header.height,
    'decodeTGA and readTGAHeader disagree on the size',
  );
  check(image.data.length === image.width * image.height * 4, 'decoded data has the wrong length');
  if (header.topDown) ctx.note('top-down');
  ctx.stage = 'dimensions';
  const kind = imageKind('fuzz.tga', input);
  if (kind === 'tga') {
    const size = imageDimensions(input, kind, 'fuzz.tga');
    check(
      size.width === header.width && size.height === header.height,
      'imageDimensions disagrees',
    );
  }
}

function exerciseHeaderImage(path: string, input: Uint8Array, ctx: Context): void {
  sniffImage(input);
  const kind = imageKind(path, input);
  const size = imageDimensions(input, kind, path);
  ctx.stage = 'check';
  check(
    Number.isInteger(size.width) &&
      Number.isInteger(size.height) &&
      size.width >= 0 &&
      size.height >= 0,
    `dimensions ${size.width}×${size.height}`,
  );
  ctx.stage = 'limits';
  checkImageSize(size, IMAGE_LIMITS, path);
  ctx.note(`kind ${kind}`);
}

// --------------------------------------------------------------------------------------- text

function exerciseSkin(text: string): void {
  const skin = parseSkin(text, 'models/players/x/head_default.skin');
  check(skin.entries.length > 0, 'a skin with no entries was accepted');
  for (const e of skin.entries) {
    check(skin.surfaces.has(e.surface), `entry "${e.surface}" is not in surfaces`);
    skinShaderFor(skin, e.surface);
    normalizeSurfaceName(e.surface);
  }
  parseSkinFileName('models/players/x/upper_red.skin');
}

function exerciseAnimation(text: string): void {
  const cfg = parseAnimationCfg(text, 'models/players/x/animation.cfg');
  check(cfg.animations.length === ANIMATION_NAMES.length, `${cfg.animations.length} animations`);
  for (const [i, anim] of cfg.animations.entries()) {
    check(cfg.byName[ANIMATION_NAMES[i]] === anim, `byName.${ANIMATION_NAMES[i]} is another row`);
    for (const ms of [0, 1, 999, 123_456, -5, 1e12]) {
      const p = frameForTime(anim, ms);
      check(
        Number.isInteger(p.frame) && Number.isInteger(p.nextFrame) && p.t >= 0 && p.t <= 1,
        `frameForTime(${ANIMATION_NAMES[i]}, ${ms}) = ${JSON.stringify(p)}`,
      );
    }
  }
}

const MAX_MATERIALS = 64;

function exerciseShader(text: string): void {
  const script = parseShaderScript(text, 'scripts/fuzz.shader');
  check(!script.ignored || script.shaders.length === 0, 'an ignored script has shaders');
  const library = buildShaderLibrary([
    { path: 'scripts/b.shader', text },
    { path: 'scripts/a.shader', text },
    { path: 'scripts/c.shader', unreadable: 'fuzz' },
  ]);
  for (const s of script.shaders.slice(0, MAX_MATERIALS)) {
    surfaceMaterial(library, s.name);
    surfaceMaterial(library, `${s.name}.tga`);
  }
  surfaceMaterial(library, 'models/players/none/here.tga');
  surfaceMaterial(library, '');
}

// ------------------------------------------------------------------------------------ targets

function textTarget(
  name: string,
  files: (c: Corpus) => readonly string[],
  words: readonly string[],
  exercise: (text: string) => void,
): Target {
  return {
    name,
    seeds: (corpus) => files(corpus).map((text) => utf8.encode(text)),
    generate: (corpus, r, log) => {
      const index = r.int(files(corpus).length);
      log.push(`${name} #${index}`);
      return utf8.encode(mutateText(files(corpus)[index], words, r, log));
    },
    exercise: (input) => exercise(utf8Decoder.decode(input)),
  };
}

function bytesTarget(
  name: string,
  files: (c: Corpus) => readonly Uint8Array[],
  mutate: (source: Uint8Array, r: Random, log: Log) => Uint8Array,
  exercise: (input: Uint8Array, ctx: Context) => void,
): Target {
  return {
    name,
    seeds: (corpus) => [...files(corpus)],
    generate: (corpus, r, log) => {
      const list = files(corpus);
      const index = r.int(list.length);
      log.push(`${name} #${index}`);
      return mutate(list[index], r, log);
    },
    exercise,
  };
}

/** Every reader the fuzzer knows, by name. */
export const TARGETS: readonly Target[] = [
  bytesTarget('md3', (c) => c.md3, mutateMD3, exerciseMD3),
  bytesTarget('pk3', (c) => c.pk3, mutateZip, exercisePK3),
  bytesTarget('tga', (c) => c.tga, mutateTGA, exerciseTGA),
  bytesTarget(
    'png',
    (c) => c.png,
    mutatePNG,
    (b, ctx) => exerciseHeaderImage('fuzz.png', b, ctx),
  ),
  bytesTarget(
    'jpeg',
    (c) => c.jpeg,
    mutateJPEG,
    (b, ctx) => exerciseHeaderImage('fuzz.jpg', b, ctx),
  ),
  textTarget('skin', (c) => c.skin, SKIN_WORDS, exerciseSkin),
  textTarget('animation', (c) => c.animation, ANIMATION_WORDS, exerciseAnimation),
  textTarget('shader', (c) => c.shader, SHADER_WORDS, exerciseShader),
];

export function target(name: string): Target {
  const found = TARGETS.find((t) => t.name === name);
  if (found === undefined) {
    throw new Error(`no fuzz target "${name}": one of ${TARGETS.map((t) => t.name).join(', ')}`);
  }
  return found;
}
