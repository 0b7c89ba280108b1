/**
 * The page's PNG snapshot on a transparent background: pixels drawn over transparent black hold
 * colour times alpha, and are divided back before they become the PNG's (straight) colours.
 */
import { describe, expect, it } from 'vitest';
import { unpremultiply } from '../../src/three/snapshot.js';

describe('unpremultiply', () => {
  it('gives an antialiased edge its colour back, and leaves opaque and empty pixels alone', () => {
    // Red at half coverage, opaque green, nothing, a dark blue quarter.
    const pixels = new Uint8Array([128, 0, 0, 128, 0, 200, 0, 255, 0, 0, 0, 0, 0, 0, 16, 64]);
    unpremultiply(pixels);
    expect([...pixels]).toEqual([255, 0, 0, 128, 0, 200, 0, 255, 0, 0, 0, 0, 0, 0, 64, 64]);
  });

  it('never overflows a channel that rounding put above its alpha', () => {
    const pixels = new Uint8Array([10, 9, 0, 9]);
    unpremultiply(pixels);
    expect([...pixels]).toEqual([255, 255, 0, 9]);
  });
});
