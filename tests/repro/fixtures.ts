/**
 * The hostile content of issue 14, built from a few lines each (nothing committed as megabytes):
 * for the regression tests in this folder and for `npm run bench`'s hostile cases.
 */
import { zipSync } from 'fflate';
import { MD3_HEADER_SIZE } from '../../src/formats/md3/constants.js';
import { writeMD3 } from '../../src/formats/md3/write.js';
import type { VFSFile } from '../../src/formats/vfs.js';
import { boxSurface, makeModel } from '../utils/md3-fixtures.js';

const encoder = new TextEncoder();

/** A 24-bit run-length TGA (type 10) of one colour: 4 bytes per 128 pixels. */
export function rleTGA(width: number, height: number, bgr: [number, number, number]): Uint8Array {
  const pixels = width * height;
  const packets = Math.ceil(pixels / 128);
  const out = new Uint8Array(18 + packets * 4);
  out[2] = 10;
  out[12] = width & 0xff;
  out[13] = width >> 8;
  out[14] = height & 0xff;
  out[15] = height >> 8;
  out[16] = 24;
  out[17] = 0x20; // top-left origin
  let left = pixels;
  for (let p = 0; p < packets; p++) {
    const run = Math.min(128, left);
    left -= run;
    out.set([0x80 | (run - 1), ...bgr], 18 + p * 4);
  }
  return out;
}

/** A model of `surfaces` boxes, each naming its own image `models/hostile/sN.tga`. */
export function manySurfacesMD3(surfaces: number): Uint8Array {
  const model = makeModel(1);
  model.surfaces = Array.from({ length: surfaces }, (_, i) => {
    const s = boxSurface(`s${i}`, 1);
    s.shaders = [{ name: `models/hostile/s${i}.tga`, index: 0 }];
    return s;
  });
  return writeMD3(model);
}

/**
 * The texture bomb: a pk3 of one model whose `surfaces` surfaces each have their own
 * `size`×`size` RLE TGA (issue 14: 60 surfaces of 4096×4096 in 66 kB took 23 s and a 3.86 GB
 * heap).
 */
export function textureBombPk3(surfaces: number, size: number): Uint8Array {
  const files: Record<string, Uint8Array> = {
    'models/hostile/box.md3': manySurfacesMD3(surfaces),
  };
  for (let i = 0; i < surfaces; i++) {
    files[`models/hostile/s${i}.tga`] = rleTGA(size, size, [i * 4, 128, 255 - i * 4]);
  }
  return zipSync(files, { level: 1 });
}

/**
 * An MD3 of `bytes` bytes that is nearly all frames (zeros but for the header): no surfaces, no
 * tags. Issue 14: 256 MB of it, 250 kB compressed, cost 1.7 GB.
 */
export function framesOnlyMD3(bytes: number): Uint8Array {
  const frames = Math.floor((bytes - MD3_HEADER_SIZE) / 56);
  const end = MD3_HEADER_SIZE + frames * 56;
  const out = new Uint8Array(end);
  const v = new DataView(out.buffer);
  out.set(encoder.encode('IDP3'), 0);
  v.setInt32(4, 15, true);
  v.setInt32(76, frames, true);
  v.setInt32(92, MD3_HEADER_SIZE, true); // ofsFrames
  v.setInt32(96, end, true); // ofsTags
  v.setInt32(100, end, true); // ofsSurfaces
  v.setInt32(104, end, true); // ofsEnd
  return out;
}

/** {@link framesOnlyMD3} in a deflated pk3, at `models/hostile/frames.md3`. */
export function framesOnlyPk3(bytes: number): Uint8Array {
  return zipSync({ 'models/hostile/frames.md3': framesOnlyMD3(bytes) }, { level: 1 });
}

/**
 * A stored pk3 with one entry of `size` bytes whose CRC check fails (issue 14: a 200 MB one read
 * ten times cost 27 s of CPU), beside a small good one.
 */
export function badCrcPk3(size: number): Uint8Array {
  const big = new Uint8Array(size);
  big.set(encoder.encode('BADMARK'), 0);
  const bytes = zipSync(
    {
      'models/hostile/big.bin': [big, { level: 0 }],
      'models/hostile/good.txt': [encoder.encode('good'), { level: 0 }],
    },
    { level: 0 },
  );
  // The first byte of big.bin's data: just after its local header (30 bytes + its name).
  const at = 30 + 'models/hostile/big.bin'.length;
  bytes[at] ^= 0x20;
  return bytes;
}

/**
 * `files` shader scripts of `shaders` definitions each (issue 14: 4096 x 2000 ran past 60 s), as
 * loose files sharing one buffer: the text is `files` times the buffer, the memory once.
 */
export function shaderFlood(files: number, shaders: number): VFSFile[] {
  let text = '';
  for (let i = 0; i < shaders; i++) {
    text += `models/flood/s${i}\n{\n\tcull none\n\t{\n\t\tmap models/flood/s${i}.tga\n\t\trgbGen lightingDiffuse\n\t}\n}\n`;
  }
  const bytes = encoder.encode(text);
  return Array.from({ length: files }, (_, i) => ({
    path: `scripts/flood${String(i).padStart(4, '0')}.shader`,
    bytes,
  }));
}

/** A skin of 2e8 newlines then a NUL (issue 14: naming its line ran Node out of memory). */
export function newlineSkinText(newlines = 2e8): string {
  return `${'\n'.repeat(newlines)}\0`;
}

/**
 * Issue 14's 200 kB pk3: a player `evil` whose upper skin is {@link newlineSkinText} (it crashed
 * the page, and `md3-toon render` died of an uncaught Playwright error).
 */
export function newlineSkinPk3(): Uint8Array {
  const part = (tags: string[]) => {
    const m = makeModel(1);
    m.tags.names = tags;
    return writeMD3(m);
  };
  const p = 'models/players/evil/';
  return zipSync(
    {
      [`${p}lower.md3`]: part(['tag_torso', 'tag_x']),
      [`${p}upper.md3`]: part(['tag_torso', 'tag_head']),
      [`${p}head.md3`]: part(['tag_head', 'tag_x']),
      [`${p}lower_default.skin`]: encoder.encode('box_a,models/players/evil/a.tga\n'),
      [`${p}upper_default.skin`]: encoder.encode(newlineSkinText()),
      [`${p}head_default.skin`]: encoder.encode('box_a,models/players/evil/a.tga\n'),
    },
    { level: 9 },
  );
}

/**
 * A player `models/players/frail/` whose LOD 1 upper part, lower skin and head texture are
 * broken as `broken` says (each a file the engine would skip), with good files beside them.
 */
export function frailPlayerFiles(broken: ReadonlySet<'lod' | 'skin' | 'image'>): VFSFile[] {
  const dir = 'models/players/frail/';
  const withTags = (names: string[]) => {
    const model = makeModel(2);
    const n = names.length;
    model.tags = {
      names,
      origins: new Float32Array(2 * n * 3),
      axes: new Float32Array(2 * n * 9).map((_, i) => ((i % 9) % 4 === 0 ? 1 : 0)),
    };
    model.surfaces.forEach((s, i) => {
      s.name = `box${i}`;
      s.shaders = [];
    });
    return writeMD3(model);
  };
  const lower = withTags(['tag_torso']);
  const upper = withTags(['tag_head', 'tag_weapon']);
  const head = withTags([]);
  const good = rleTGA(4, 4, [30, 30, 200]);
  const truncated = good.slice(0, 20);
  const files: Record<string, Uint8Array | string> = {
    [`${dir}lower.md3`]: lower,
    [`${dir}upper.md3`]: upper,
    [`${dir}head.md3`]: head,
    [`${dir}lower_1.md3`]: lower,
    [`${dir}upper_1.md3`]: broken.has('lod') ? upper.slice(0, 200) : upper,
    [`${dir}head_1.md3`]: head,
    [`${dir}lower_default.skin`]: broken.has('skin')
      ? 'box0,models/players/frail/blue.tga\n\0'
      : 'box0,models/players/frail/blue.tga\n',
    [`${dir}upper_default.skin`]: 'box0,models/players/frail/blue.tga\n',
    [`${dir}head_default.skin`]: 'box0,models/players/frail/face.tga\n',
    [`${dir}blue.tga`]: good,
    [`${dir}face.tga`]: broken.has('image') ? truncated : good,
  };
  return Object.entries(files).map(([path, v]) => ({
    path,
    bytes: typeof v === 'string' ? encoder.encode(v) : v,
  }));
}

/**
 * The largest content the default budgets let through: a 31.5 MiB model (1024 frames, one
 * surface of 3900 vertices and 8190 triangles, one box) and two 4096x4096 textures (32 Mi pixels).
 */
export function largestModelPk3(): Uint8Array {
  const model = makeModel(1024);
  const surface = boxSurface('big', 1);
  const verts = 3900;
  const frames = 1024;
  surface.numVerts = verts;
  surface.numFrames = frames;
  surface.positions = new Float32Array(frames * verts * 3).map((_, i) => (i % 97) - 48);
  surface.normals = new Float32Array(frames * verts * 3).fill(0.57735);
  surface.packedNormals = new Uint16Array(frames * verts);
  surface.st = new Float32Array(verts * 2);
  surface.indices = new Uint32Array(
    Array.from({ length: 8190 * 3 }, (_, i) => (i % 3) + (Math.floor(i / 3) % (verts - 2))),
  );
  surface.shaders = [{ name: 'models/worst/a.tga', index: 0 }];
  const second = boxSurface('b', 1024, 8, 0);
  second.shaders = [{ name: 'models/worst/b.tga', index: 0 }];
  model.surfaces = [surface, second];
  return zipSync(
    {
      'models/worst/worst.md3': writeMD3(model),
      'models/worst/a.tga': rleTGA(4096, 4096, [10, 20, 30]),
      'models/worst/b.tga': rleTGA(4096, 4096, [30, 20, 10]),
    },
    { level: 1 },
  );
}

/**
 * Issue 15's partial packs: player `aaa` with its three models and no .skin file, `bbb` without
 * head.md3, and `ccc` with only a red skin (its texture a red TGA), no default one; with
 * `brokenFirst`, also `aa` (first by name) whose upper.md3 is cut short.
 */
export function partialPlayersPk3(options: { brokenFirst?: boolean } = {}): Uint8Array {
  const part = (tags: string[]) => {
    const m = makeModel(1);
    const n = tags.length;
    m.tags = {
      names: tags,
      origins: new Float32Array(n * 3),
      axes: new Float32Array(n * 9).map((_, i) => ((i % 9) % 4 === 0 ? 1 : 0)),
    };
    m.surfaces.forEach((s, i) => {
      s.name = `box${i}`;
    });
    return writeMD3(m);
  };
  const player = (name: string, parts: readonly string[]): Record<string, Uint8Array> => {
    const out: Record<string, Uint8Array> = {};
    const tags: Record<string, string[]> = {
      lower: ['tag_torso'],
      upper: ['tag_head', 'tag_weapon'],
      head: [],
    };
    for (const p of parts) out[`models/players/${name}/${p}.md3`] = part(tags[p] ?? []);
    return out;
  };
  const files: Record<string, Uint8Array> = {
    ...player('aaa', ['lower', 'upper', 'head']),
    ...player('bbb', ['lower', 'upper']),
    ...player('ccc', ['lower', 'upper', 'head']),
    'models/players/ccc/red.tga': rleTGA(8, 8, [30, 30, 220]),
  };
  if (options.brokenFirst) {
    // "aa" sorts first; its upper.md3 is cut short.
    Object.assign(files, player('aa', ['lower', 'upper', 'head']));
    files['models/players/aa/upper.md3'] = (files['models/players/aa/upper.md3'] ?? []).slice(
      0,
      150,
    );
  }
  for (const p of ['lower', 'upper', 'head']) {
    files[`models/players/ccc/${p}_red.skin`] = encoder.encode(
      'box0,models/players/ccc/red.tga\nbox1,models/players/ccc/red.tga\n',
    );
  }
  return zipSync(files, { level: 1 });
}

/** Where each tag is (Z up): the parts stand one on the other, the weapon to the side. */
const TAG_ORIGINS: Record<string, [number, number, number]> = {
  tag_torso: [0, 0, 10],
  tag_head: [0, 0, 10],
  tag_weapon: [8, 0, 4],
};

/** A player part with these tags (identity axes) and `frames` frames, surfaces box0 and box1. */
function playerPart(tags: string[], frames = 1): Uint8Array {
  const m = makeModel(frames);
  const n = tags.length;
  m.tags = {
    names: tags,
    origins: new Float32Array(frames * n * 3).map(
      (_, i) => TAG_ORIGINS[tags[Math.floor(i / 3) % n] ?? '']?.[i % 3] ?? 0,
    ),
    axes: new Float32Array(frames * n * 9).map((_, i) => ((i % 9) % 4 === 0 ? 1 : 0)),
  };
  m.surfaces.forEach((s, i) => {
    s.name = `box${i}`;
  });
  return writeMD3(m);
}

const PART_TAGS: Record<string, string[]> = {
  lower: ['tag_torso'],
  upper: ['tag_head', 'tag_weapon'],
  head: [],
};

/**
 * Issue 15's game folder `baseq3/` as a user has it, as dropped files:
 * - `pak0.pk3`: player `base` (10-frame legs, skins naming `skin.tga`, a blue skin.tga, an
 *   animation.cfg whose legs run to frame 9) and a shader script;
 * - `pak1.pk3`, a patch: `base`'s lower.md3 again with 3 frames, and its LOD 1 models;
 * - `pak2.pk3`: player `modelsonly`, its models without skins;
 * - `pak3.pk3`: player `headless`, no head.md3;
 * - `zz.pk3dir/`: `base`'s head skin again, naming `face.tga` (in the folder);
 * - a loose `models/players/base/skin.tga`, red, over pak0's blue one.
 */
export function gameFolderFiles(): VFSFile[] {
  const dir = 'models/players/base/';
  const skin = (image: string) => encoder.encode(`box0,${dir}${image}\nbox1,${dir}${image}\n`);
  const cfg = encoder.encode(
    Array.from({ length: 25 }, (_, i) => (i < 6 ? '0 1 1 10' : '0 10 10 10')).join('\n'),
  );
  const pak0 = zipSync(
    {
      [`${dir}lower.md3`]: playerPart(PART_TAGS.lower, 10),
      [`${dir}upper.md3`]: playerPart(PART_TAGS.upper),
      [`${dir}head.md3`]: playerPart(PART_TAGS.head),
      [`${dir}lower_default.skin`]: skin('skin.tga'),
      [`${dir}upper_default.skin`]: skin('skin.tga'),
      [`${dir}head_default.skin`]: skin('skin.tga'),
      [`${dir}skin.tga`]: rleTGA(8, 8, [220, 40, 30]),
      [`${dir}animation.cfg`]: cfg,
    },
    { level: 1 },
  );
  const pak1 = zipSync(
    {
      [`${dir}lower.md3`]: playerPart(PART_TAGS.lower, 3),
      [`${dir}lower_1.md3`]: playerPart(PART_TAGS.lower, 3),
      [`${dir}upper_1.md3`]: playerPart(PART_TAGS.upper),
      [`${dir}head_1.md3`]: playerPart(PART_TAGS.head),
    },
    { level: 1 },
  );
  const parts = (name: string, which: string[]) =>
    Object.fromEntries(
      which.map((p) => [`models/players/${name}/${p}.md3`, playerPart(PART_TAGS[p] ?? [])]),
    );
  const pak2 = zipSync(parts('modelsonly', ['lower', 'upper', 'head']), { level: 1 });
  const pak3 = zipSync(parts('headless', ['lower', 'upper']), { level: 1 });
  return [
    { path: 'baseq3/pak0.pk3', bytes: pak0 },
    { path: 'baseq3/pak1.pk3', bytes: pak1 },
    { path: 'baseq3/pak2.pk3', bytes: pak2 },
    { path: 'baseq3/pak3.pk3', bytes: pak3 },
    { path: `baseq3/zz.pk3dir/${dir}head_default.skin`, bytes: skin('face.tga') },
    { path: `baseq3/zz.pk3dir/${dir}face.tga`, bytes: rleTGA(8, 8, [30, 200, 30]) },
    { path: `baseq3/${dir}skin.tga`, bytes: rleTGA(8, 8, [30, 30, 220]) },
  ];
}
