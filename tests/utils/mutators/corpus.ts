/**
 * The inputs the mutators start from: real files from the OpenArena player pack (the smallest
 * models and images, every skin, animation.cfg and shader script), and small hand-made files for
 * the shapes the pack lacks (grey and raw TGAs, PNG, JPEG, zips with stored entries, data
 * descriptors and comments).
 */
import { strToU8, Zip, ZipDeflate, ZipPassThrough, zipSync } from 'fflate';
import { PNG } from 'pngjs';
import { PK3Archive, type PK3Entry } from '../../../src/formats/pk3.js';
import { makeBytes } from '../md3-fixtures.js';
import { readOpenArenaPk3 } from '../openarena.js';

export interface Corpus {
  readonly md3: readonly Uint8Array[];
  readonly pk3: readonly Uint8Array[];
  readonly tga: readonly Uint8Array[];
  readonly png: readonly Uint8Array[];
  readonly jpeg: readonly Uint8Array[];
  readonly skin: readonly string[];
  readonly animation: readonly string[];
  readonly shader: readonly string[];
}

/** Real models decoded in every case: the smallest, so that a case stays well under 1 ms. */
const REAL_MODELS = 6;
const REAL_IMAGES = 2;

function smallest(archive: PK3Archive, extension: string, n: number): PK3Entry[] {
  return archive
    .list(extension)
    .sort((a, b) => a.size - b.size || (a.path < b.path ? -1 : 1))
    .slice(0, n);
}

/** A TGA from its header fields and pixel bytes. */
function tga(
  type: number,
  width: number,
  height: number,
  bits: number,
  body: number[],
  id = '',
): Uint8Array {
  const header = new Uint8Array(18);
  header[0] = id.length;
  header[2] = type;
  header[12] = width & 0xff;
  header[13] = width >> 8;
  header[14] = height & 0xff;
  header[15] = height >> 8;
  header[16] = bits;
  header[17] = bits === 32 ? 8 : 0;
  return new Uint8Array([...header, ...strToU8(id), ...body]);
}

function tgas(): Uint8Array[] {
  const rgb = (n: number) => Array.from({ length: n * 3 }, (_, i) => (i * 37) & 0xff);
  const rgba = (n: number) => Array.from({ length: n * 4 }, (_, i) => (i * 53) & 0xff);
  const topDown = tga(2, 2, 2, 24, rgb(4));
  topDown[17] |= 0x20;
  return [
    tga(2, 4, 3, 24, rgb(12)),
    tga(2, 3, 2, 32, rgba(6), 'an image id'),
    tga(
      3,
      5,
      2,
      8,
      Array.from({ length: 10 }, (_, i) => i * 25),
    ),
    // Run-length: a run of 3 across the row end, a raw packet of 2, a run of 4 (3 x 3 = 9 pixels).
    tga(10, 3, 3, 24, [0x82, 1, 2, 3, 0x01, 4, 5, 6, 7, 8, 9, 0x83, 10, 11, 12]),
    tga(10, 2, 2, 32, [0x00, 1, 2, 3, 4, 0x82, 5, 6, 7, 8]),
    topDown,
  ];
}

function pngs(): Uint8Array[] {
  const make = (width: number, height: number, colorType: 2 | 6) => {
    const png = new PNG({ width, height, colorType: colorType === 6 ? 6 : 2 });
    for (let i = 0; i < png.data.length; i++) png.data[i] = (i * 31) & 0xff;
    return new Uint8Array(PNG.sync.write(png, { colorType }));
  };
  return [make(1, 1, 6), make(3, 2, 2), make(16, 9, 6)];
}

/** A marker segment: FF, the marker, a big-endian length that counts itself, the payload. */
function segment(marker: number, payload: number[]): number[] {
  const n = payload.length + 2;
  return [0xff, marker, n >> 8, n & 0xff, ...payload];
}

function jpegs(): Uint8Array[] {
  const app0 = segment(0xe0, [0x4a, 0x46, 0x49, 0x46, 0, 1, 1, 0, 0, 1, 0, 1, 0, 0]);
  const dqt = segment(0xdb, [0, ...Array.from({ length: 64 }, (_, i) => i + 1)]);
  const sof = (marker: number, width: number, height: number) =>
    segment(marker, [
      8,
      height >> 8,
      height & 0xff,
      width >> 8,
      width & 0xff,
      3,
      1,
      0x22,
      0,
      2,
      0x11,
      1,
      3,
      0x11,
      1,
    ]);
  const dht = segment(
    0xc4,
    [0, 0, 1, 5, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11],
  );
  const com = segment(0xfe, [...strToU8('fuzz corpus')]);
  const sos = segment(0xda, [3, 1, 0, 2, 0x11, 3, 0x11, 0, 0x3f, 0]);
  const scan = [0x12, 0x34, 0xff, 0x00, 0x56, 0xff, 0xd0, 0x78];
  const eoi = [0xff, 0xd9];
  return [
    new Uint8Array([
      0xff,
      0xd8,
      ...app0,
      ...dqt,
      ...sof(0xc0, 64, 48),
      ...dht,
      ...sos,
      ...scan,
      ...eoi,
    ]),
    new Uint8Array([0xff, 0xd8, ...com, ...dht, 0xff, 0xff, ...sof(0xc2, 300, 1), ...sos, ...eoi]),
    new Uint8Array([
      0xff,
      0xd8,
      ...app0,
      0xff,
      0x01,
      ...segment(0xcc, [0, 1]),
      ...sof(0xcf, 1, 8192),
      ...eoi,
    ]),
  ];
}

/** A zip written with data descriptors (sizes and CRC after the data), as streaming tools do. */
function streamedZip(files: [string, Uint8Array, boolean][]): Uint8Array {
  const chunks: Uint8Array[] = [];
  const zip = new Zip((error, data) => {
    if (error) throw error;
    chunks.push(data);
  });
  for (const [name, data, deflate] of files) {
    const entry = deflate ? new ZipDeflate(name, { level: 6 }) : new ZipPassThrough(name);
    zip.add(entry);
    entry.push(data, true);
  }
  zip.end();
  const out = new Uint8Array(chunks.reduce((n, c) => n + c.length, 0));
  let at = 0;
  for (const c of chunks) {
    out.set(c, at);
    at += c.length;
  }
  return out;
}

/** A copy of a zip with an archive comment. */
function withComment(zip: Uint8Array, comment: string): Uint8Array {
  const text = strToU8(comment);
  const out = new Uint8Array(zip.length + text.length);
  out.set(zip);
  out.set(text, zip.length);
  // The comment length is the EOCD's last field: the two bytes before the old end.
  out[zip.length - 2] = text.length & 0xff;
  out[zip.length - 1] = text.length >> 8;
  return out;
}

function zips(
  small: Uint8Array,
  model: Uint8Array,
  skin: string,
  cfg: string,
  shader: string,
  image: Uint8Array,
): Uint8Array[] {
  const mixed = zipSync({
    'models/players/x/': {},
    'models/players/x/lower.md3': [model, { level: 6 }],
    'models/players/x/upper.md3': [small, { level: 6 }],
    'models/players/x/head.md3': [small, { level: 0 }],
    'models/players/x/upper_default.skin': [strToU8(skin), { level: 6 }],
    'models/players/x/head_default.skin': [strToU8(skin), { level: 6 }],
    'models\\players\\x\\lower_default.skin': [strToU8(skin), { level: 0 }],
    'models/players/x/animation.cfg': [strToU8(cfg), { level: 9 }],
    'scripts/x.shader': [strToU8(shader), { level: 1 }],
    'models/players/x/skin.tga': [image, { level: 0 }],
  });
  const streamed = streamedZip([
    ['models/players/y/head.md3', model, true],
    ['models/players/y/head_default.skin', strToU8(skin), false],
    ['scripts/y.shader', strToU8(shader), true],
  ]);
  const tiny = zipSync({ 'a.cfg': [strToU8(cfg), { level: 6 }] });
  return [mixed, streamed, withComment(tiny, 'a comment, as some pk3 tools write')];
}

let cached: Corpus | undefined;

/** Loads the corpus once per process (about 0.3 s: the pack is read and its small files inflated). */
export function loadCorpus(): Corpus {
  if (cached !== undefined) return cached;
  const archive = PK3Archive.open(readOpenArenaPk3());
  const text = (e: PK3Entry) => archive.readText(e);
  const md3 = [
    makeBytes(1),
    makeBytes(3),
    ...smallest(archive, '.md3', REAL_MODELS).map((e) => archive.read(e)),
  ];
  const skin = archive.list('.skin').map(text);
  const animation = archive.list('.cfg').map(text);
  const shader = archive.list('.shader').map(text);
  const realTga = smallest(archive, '.tga', REAL_IMAGES).map((e) => archive.read(e));
  const tga = [...tgas(), ...realTga];
  cached = {
    md3,
    pk3: zips(md3[0], md3[2], skin[0], animation[0], shader[0], tga[3]),
    tga,
    png: pngs(),
    jpeg: jpegs(),
    skin: [
      ...skin,
      'h_head,"models/players/x/head.tga"\n// comment\ntag_head,\nu_torso,\n/* x */ l_legs,a.tga\n',
    ],
    animation,
    shader: [
      ...shader,
      'x\n{\n\tcull none\n\t{\n\t\tmap $lightmap\n\t\tblendFunc GL_DST_COLOR GL_ZERO\n\t}\n}\n',
    ],
  };
  return cached;
}
