import { DataTexture } from 'three';
import { describe, expect, it } from 'vitest';
import { createCelMaterial, createFrameUniforms } from '../../src/three/cel-material.js';
import { createFrameTexture, packFrames } from '../../src/three/frame-texture.js';
import { createRampTexture } from '../../src/three/ramp-texture.js';
import { buildRamp } from '../../src/toon/ramp.js';
import { makeModel } from '../utils/md3-fixtures.js';

describe('the cel material’s alpha map', () => {
  const surface = makeModel(2).surfaces[0];
  const frame = createFrameUniforms(createFrameTexture(packFrames(surface)), surface.numVerts);
  const ramp = createRampTexture(buildRamp([0.5, 0.5, 0.5]), 256);
  const map = new DataTexture(new Uint8Array(16), 2, 2);
  const alphaMap = (look: Parameters<typeof createCelMaterial>[1]['look']) =>
    createCelMaterial(frame, { ramp, look }).uniforms.alphaMap.value;

  it('is the texture where the shader reads its alpha: an alpha test or blending', () => {
    expect(alphaMap({ map, transparency: 'alphaTest', alphaFunc: 'GE128' })).toBe(map);
    expect(alphaMap({ map, transparency: 'blend' })).toBe(map);
  });

  it('is none on an opaque surface, so that its texture is never bound (nor uploaded)', () => {
    // A flat-coloured opaque surface samples no texture: binding one made three.js upload it
    // and build its mipmaps, every image of every player shown.
    expect(alphaMap({ map, transparency: 'opaque' })).toBeNull();
    expect(alphaMap({ map })).toBeNull();
    expect(alphaMap(undefined)).toBeNull();
  });
});
