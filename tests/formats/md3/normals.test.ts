import { describe, expect, it } from 'vitest';
import { decodeNormal, encodeNormal } from '../../../src/formats/md3/normals.js';

const code = (lat: number, lng: number) => (lat << 8) | lng;
/** The engine's sine table entry i: sin(i * 360 / 1023 degrees), in float. */
const engineSin = (i: number) =>
  Math.fround(Math.sin((Math.fround(Math.fround(i * 360) / 1023) * Math.PI) / 180));

describe('MD3 normal codes', () => {
  it.each([
    // [lat, lng, expected x, y, z]: lat is the high byte, lng the low byte, 1/256 turn each.
    [0, 0, 0, 0, 1],
    [0, 64, 1, 0, 0],
    [64, 64, 0, 1, 0],
    [128, 64, -1, 0, 0],
    [192, 64, 0, -1, 0],
    [0, 128, 0, 0, -1],
    [32, 32, 0.5, 0.5, Math.SQRT1_2],
    [64, 0, 0, 0, 1],
  ])('lat %i lng %i decodes to (%f, %f, %f)', (lat, lng, x, y, z) => {
    const n = decodeNormal(code(lat, lng));
    // The engine's table steps by 1/1023 turn, so values differ from the ideal by < 0.4 degrees.
    expect(n[0]).toBeCloseTo(x, 2);
    expect(n[1]).toBeCloseTo(y, 2);
    expect(n[2]).toBeCloseTo(z, 2);
  });

  it('reproduces the engine sine table to the bit', () => {
    const [x, y, z] = decodeNormal(code(37, 91));
    const lat = 37 * 4;
    const lng = 91 * 4;
    expect(x).toBe(Math.fround(engineSin((lat + 256) & 1023) * engineSin(lng)));
    expect(y).toBe(Math.fround(engineSin(lat) * engineSin(lng)));
    expect(z).toBe(engineSin((lng + 256) & 1023));
    // Not the ideal cos(0) = 1: the engine's quirk, kept on purpose.
    expect(decodeNormal(0)[2]).toBe(engineSin(256));
    expect(decodeNormal(0)[2]).not.toBe(1);
  });

  it('is not the byte-swapped or /255 decoding', () => {
    // Swapped bytes would read lng 0 here and decode to +Z.
    expect(decodeNormal(code(0, 64))[2]).toBeCloseTo(0, 2);
    // Dividing by 255 would put lng 255 at a full turn (z = 1); it is 255/256 of one.
    expect(decodeNormal(code(0, 255))[2]).toBeCloseTo(Math.cos((2 * Math.PI * 255) / 256), 2);
  });

  it('gives vectors within 0.4% of unit length for every code, as the engine table does', () => {
    let worst = 0;
    for (let i = 0; i < 65536; i++)
      worst = Math.max(worst, Math.abs(Math.hypot(...decodeNormal(i)) - 1));
    expect(worst).toBeGreaterThan(1e-3);
    expect(worst).toBeLessThan(4e-3);
  });

  it('encodes to the nearest code: decode(encode(decode(c))) == decode(c)', () => {
    let worst = 0;
    for (let c = 0; c < 65536; c++) {
      const n = decodeNormal(c);
      const m = decodeNormal(encodeNormal(n[0], n[1], n[2]));
      worst = Math.max(worst, Math.hypot(m[0] - n[0], m[1] - n[1], m[2] - n[2]));
    }
    expect(worst).toBeLessThan(0.012);
    expect(encodeNormal(0, 0, 5)).toBe(0);
    expect(encodeNormal(0, 0, -1)).toBe(128);
    expect(encodeNormal(0, 0, 0)).toBe(0);
  });
});
