import { readFileSync } from 'node:fs';
import { NearestFilter, RGBAIntegerFormat, ShortType } from 'three';
import { describe, expect, it } from 'vitest';
import { parseMD3 } from '../../src/formats/md3/read.js';
import type { MD3Surface } from '../../src/formats/md3/types.js';
import { PK3Archive } from '../../src/formats/pk3.js';
import {
  createFrameTexture,
  FRAME_TEXEL_BYTES,
  FrameUploads,
  frameRanges,
  frameTexel,
  frameTextureBytes,
  PACK_FRAMES_DEFAULTS,
  type PackedFrames,
  packFrames,
  unpackNormal,
  unpackNormalCode,
  unpackPosition,
} from '../../src/three/frame-texture.js';
import { boxSurface } from '../utils/md3-fixtures.js';
import { readOpenArenaPk3 } from '../utils/openarena.js';

/** Checks every (frame, vertex) decodes to the parser's position, normal code and normal. */
function expectRoundTrip(surface: MD3Surface, packed: PackedFrames): void {
  const { numVerts, numFrames, positions, normals, packedNormals } = surface;
  let worstNormal = 0;
  for (let f = 0; f < numFrames; f++) {
    for (let v = 0; v < numVerts; v++) {
      const i = f * numVerts + v;
      const [x, y] = frameTexel(f, v, numVerts, packed.width);
      if (x >= packed.width || y >= packed.height || y * packed.width + x !== i) {
        throw new Error(`${surface.name}: frame ${f} vertex ${v} at (${x}, ${y})`);
      }
      const p = unpackPosition(packed, f, v);
      if (
        p[0] !== positions[i * 3] ||
        p[1] !== positions[i * 3 + 1] ||
        p[2] !== positions[i * 3 + 2]
      ) {
        throw new Error(`${surface.name}: frame ${f} vertex ${v} position ${p} differs`);
      }
      if (unpackNormalCode(packed, f, v) !== packedNormals[i]) {
        throw new Error(`${surface.name}: frame ${f} vertex ${v} normal code differs`);
      }
      const n = unpackNormal(packed, f, v);
      for (let c = 0; c < 3; c++)
        worstNormal = Math.max(worstNormal, Math.abs(n[c] - normals[i * 3 + c]));
    }
  }
  expect(worstNormal).toBeLessThan(1e-6);
}

/** A surface of `numVerts` × `numFrames` with distinct int16 positions and codes. */
function syntheticSurface(numVerts: number, numFrames: number): MD3Surface {
  const count = numVerts * numFrames;
  const positions = new Float32Array(count * 3);
  const packedNormals = new Uint16Array(count);
  for (let i = 0; i < count; i++) {
    positions[i * 3] = (((i * 7) % 65536) - 32768) / 64;
    positions[i * 3 + 1] = 32767 / 64;
    positions[i * 3 + 2] = -32768 / 64;
    packedNormals[i] = (i * 31) & 0xffff;
  }
  return {
    name: 'synthetic',
    flags: 0,
    numFrames,
    numVerts,
    shaders: [],
    indices: new Uint32Array(0),
    st: new Float32Array(numVerts * 2),
    positions,
    normals: new Float32Array(count * 3),
    packedNormals,
  };
}

describe('packFrames', () => {
  it('round-trips every frame and vertex of a box', () => {
    const surface = boxSurface('box', 5, 8, 3);
    const packed = packFrames(surface);
    expect(packed).toMatchObject({ width: 40, height: 1, numVerts: 8, numFrames: 5 });
    expect(packed.data.length).toBe(40 * 4);
    expectRoundTrip(surface, packed);
  });

  it('wraps rows at maxTextureSize with padding under one texel a row', () => {
    const surface = boxSurface('box', 5);
    const packed = packFrames(surface, { maxTextureSize: 7 });
    expect(packed).toMatchObject({ width: 7, height: 6 });
    expect(frameTexel(4, 3, 8, 7)).toEqual([35 % 7, 5]);
    expectRoundTrip(surface, packed);
    expect(packed.data.subarray(40 * 4)).toEqual(new Int16Array(2 * 4));
  });

  it('stores the int16 extremes and every normal code bit', () => {
    const surface = syntheticSurface(300, 250);
    const packed = packFrames(surface);
    for (const [f, v] of [
      [0, 0],
      [249, 299],
      [123, 45],
    ]) {
      const i = f * 300 + v;
      expect(unpackPosition(packed, f, v)).toEqual([
        ...surface.positions.subarray(i * 3, i * 3 + 3),
      ]);
      expect(unpackNormalCode(packed, f, v)).toBe(surface.packedNormals[i]);
    }
    expect(unpackPosition(packed, 0, 0)[2]).toBe(-512);
  });

  it("fits the engine's largest surface, 1000 vertices × 1024 frames, in 4096 wide", () => {
    const packed = packFrames(syntheticSurface(1000, 1024));
    expect(PACK_FRAMES_DEFAULTS.maxTextureSize).toBe(4096);
    expect(packed.width).toBeLessThanOrEqual(4096);
    expect(packed.height).toBe(250);
    expect(packed.width * packed.height).toBeGreaterThanOrEqual(1000 * 1024);
    expect(frameTextureBytes(packed)).toBe(1000 * 1024 * FRAME_TEXEL_BYTES);
    const small = packFrames(syntheticSurface(1000, 1024), { maxTextureSize: 2048 });
    expect(small).toMatchObject({ width: 2048, height: 500 });
  });

  it('rejects surfaces that do not fit or positions no MD3 file holds', () => {
    expect(() => packFrames(boxSurface('box', 5), { maxTextureSize: 4 })).toThrow(
      /surface "box" needs 40 texels, more than 4×4/,
    );
    const odd = boxSurface('odd', 2);
    odd.positions[7] = 1 / 128;
    expect(() => packFrames(odd)).toThrow(
      /surface "odd" frame 0 vertex 2: 0.0078125 is not an int16 multiple of 1\/64/,
    );
    const far = boxSurface('far', 2);
    far.positions[0] = 512;
    expect(() => packFrames(far)).toThrow(RangeError);
    const short = boxSurface('short', 2);
    short.numFrames = 3;
    expect(() => packFrames(short)).toThrow(/holds 16 positions and 16 normals for 8 vertices × 3/);
    expect(() => unpackPosition(packFrames(boxSurface('box', 2)), 2, 0)).toThrow(RangeError);
  });
});

describe('createFrameTexture', () => {
  it('makes an unfiltered RGBA16I texture over the packed data', () => {
    const packed = packFrames(boxSurface('box', 3));
    const texture = createFrameTexture(packed);
    expect(texture.format).toBe(RGBAIntegerFormat);
    expect(texture.type).toBe(ShortType);
    expect(texture.internalFormat).toBe('RGBA16I');
    expect(texture.magFilter).toBe(NearestFilter);
    expect(texture.minFilter).toBe(NearestFilter);
    expect(texture.generateMipmaps).toBe(false);
    expect(texture.flipY).toBe(false);
    expect(texture.image).toMatchObject({ width: 24, height: 1 });
    expect(texture.image.data).toBe(packed.data);
  });
});

describe('shaders/frame-fetch.glsl', () => {
  const glsl = readFileSync(new URL('../../shaders/frame-fetch.glsl', import.meta.url), 'utf8');

  it('declares the fetch functions and uniforms the CPU formula mirrors', () => {
    expect(glsl).toContain('uniform highp isampler2D md3Frames;');
    expect(glsl).toContain('uniform int md3NumVerts;');
    expect(glsl).toContain('int i = frame * md3NumVerts + vertex;');
    expect(glsl).toContain('ivec2(i % width, i / width)');
    expect(glsl).toMatch(/vec3 md3Position\(int frame, int vertex\)/);
    expect(glsl).toMatch(/vec3 md3Normal\(int frame, int vertex\)/);
    expect(glsl).toContain('.w & 0xffff');
    expect(glsl).toContain('/ 1023.0');
    expect(glsl).toContain('(1.0 / 64.0)');
  });
});

describe('OpenArena players', () => {
  const archive = PK3Archive.open(readOpenArenaPk3());
  const models = archive.list('.md3').map((entry) => ({
    name: entry.name,
    bytes: archive.read(entry),
  }));

  it('round-trip every frame and vertex of every surface', () => {
    expect(models.length).toBeGreaterThan(0);
    for (const { bytes } of models) {
      for (const surface of parseMD3(bytes).surfaces) expectRoundTrip(surface, packFrames(surface));
    }
  });

  it('take at most the MD3 file size on the GPU', () => {
    let largest = { count: 0, gpu: 0, file: 0 };
    for (const { bytes } of models) {
      let gpu = 0;
      for (const surface of parseMD3(bytes).surfaces) {
        const surfaceBytes = frameTextureBytes(packFrames(surface));
        gpu += surfaceBytes;
        const count = surface.numVerts * surface.numFrames;
        if (count > largest.count) largest = { count, gpu: surfaceBytes, file: bytes.length };
      }
      expect(gpu).toBeLessThanOrEqual(bytes.length);
    }
    expect(largest.gpu).toBeLessThanOrEqual(largest.file);
  });
});

describe('frameRanges', () => {
  it('covers exactly the frame’s texels, one range per texture row, in order', () => {
    for (const [numVerts, numFrames, maxTextureSize] of [
      [7, 5, 16],
      [100, 33, 64],
      [1000, 190, 4096],
      [3, 2, 4096],
      [64, 4, 64],
    ] as const) {
      const packed = packFrames(syntheticSurface(numVerts, numFrames), { maxTextureSize });
      for (const frame of [0, 1, numFrames - 1]) {
        const ranges = frameRanges(packed, frame);
        let next = frame * numVerts * 4;
        for (const { start, count } of ranges) {
          expect(start).toBe(next);
          expect(count % 4).toBe(0);
          expect(count).toBeGreaterThan(0);
          // Within one row of the texture: three.js uploads a range as one row.
          const row = Math.floor(start / 4 / packed.width);
          expect(Math.floor((start + count - 4) / 4 / packed.width)).toBe(row);
          next = start + count;
        }
        expect(next).toBe((frame + 1) * numVerts * 4);
      }
    }
  });
});

describe('FrameUploads', () => {
  it('adds a frame’s ranges once, and marks the texture for upload', () => {
    const packed = packFrames(syntheticSurface(100, 33), { maxTextureSize: 64 });
    const texture = createFrameTexture(packed);
    const uploads = new FrameUploads(texture, packed);
    const version = texture.version;
    uploads.need(3);
    expect(texture.updateRanges).toEqual(frameRanges(packed, 3));
    expect(texture.version).toBe(version + 1);
    uploads.need(3);
    uploads.need(-1);
    uploads.need(33);
    expect(texture.updateRanges).toEqual(frameRanges(packed, 3));
    expect(texture.version).toBe(version + 1);
    uploads.need(0);
    expect(texture.updateRanges).toEqual([...frameRanges(packed, 3), ...frameRanges(packed, 0)]);
  });

  it('sends every frame once a second renderer, or a restored context, draws it', () => {
    const packed = packFrames(syntheticSurface(10, 4));
    const all = [0, 1, 2, 3].flatMap((f) => frameRanges(packed, f));
    for (const [first, second] of [
      [{ properties: {} }, { properties: {} }],
      // One renderer whose context was lost and restored: three.js made new properties.
      [{ properties: {} }, undefined],
    ] as const) {
      const texture = createFrameTexture(packed);
      const uploads = new FrameUploads(texture, packed);
      const renderer: { properties?: object } = first;
      uploads.drawnBy(renderer);
      uploads.need(2);
      uploads.drawnBy(renderer);
      texture.clearUpdateRanges();
      if (second) uploads.drawnBy(second);
      else {
        renderer.properties = {};
        uploads.drawnBy(renderer);
      }
      expect(texture.updateRanges).toEqual(all);
      // And no frame twice after that.
      texture.clearUpdateRanges();
      uploads.need(1);
      uploads.drawnBy({ properties: {} });
      expect(texture.updateRanges).toEqual([]);
    }
  });

  it('leaves a texture without partial uploads to be sent whole', () => {
    const packed = packFrames(syntheticSurface(10, 4));
    const texture = createFrameTexture(packed);
    Object.defineProperty(texture, 'addUpdateRange', { value: undefined });
    const version = texture.version;
    new FrameUploads(texture, packed).need(1);
    expect(texture.updateRanges).toEqual([]);
    expect(texture.version).toBe(version);
  });
});
