import { GifReader } from 'omggif';
import { describe, expect, it } from 'vitest';
import { cellsOf, encodeGIF } from '../../src/app/gif.js';

/** A `w` x `h` RGBA picture: a background and a square of `color` at `x`. */
function picture(w: number, h: number, x: number, color: number[], alpha = 255): Uint8Array {
  const out = new Uint8Array(w * h * 4);
  for (let i = 0; i < w * h; i++) {
    const px = i % w;
    const py = Math.floor(i / w);
    const inside = px >= x && px < x + 4 && py >= 2 && py < 6;
    out.set(inside ? [...color, 255] : [32, 36, 44, alpha], i * 4);
  }
  return out;
}

function decode(bytes: Uint8Array) {
  const reader = new GifReader(bytes);
  return Array.from({ length: reader.numFrames() }, (_, i) => {
    const frame = new Uint8Array(reader.width * reader.height * 4);
    reader.decodeAndBlitFrameRGBA(i, frame);
    return { pixels: frame, delay: reader.frameInfo(i).delay };
  });
}

describe('encodeGIF', () => {
  it('writes each frame, its colours kept, its delay in hundredths', () => {
    const frames = [picture(12, 8, 0, [200, 40, 40]), picture(12, 8, 6, [40, 200, 40])];
    const decoded = decode(encodeGIF(frames, 12, 8, { delay: 120 }));
    expect(decoded).toHaveLength(2);
    for (const [i, frame] of decoded.entries()) {
      expect(frame.delay).toBe(12);
      for (let p = 0; p < frame.pixels.length; p++) {
        expect(
          Math.abs(frame.pixels[p] - frames[i][p]),
          `frame ${i} byte ${p}`,
        ).toBeLessThanOrEqual(8);
      }
    }
  });

  it('keeps a transparent background transparent', () => {
    const frames = [picture(12, 8, 2, [200, 40, 40], 0)];
    const [frame] = decode(encodeGIF(frames, 12, 8, { delay: 100 }));
    expect(frame.pixels[3]).toBe(0);
    // The square stays opaque.
    expect(frame.pixels[(3 * 12 + 3) * 4 + 3]).toBe(255);
  });
});

describe('cellsOf', () => {
  it("cuts a sheet's cells out, left to right, top to bottom", () => {
    // A 3 x 2 sheet of 2 x 1 cells, each cell's pixels its index.
    const sheet = new Uint8Array(6 * 2 * 4);
    for (let y = 0; y < 2; y++) {
      for (let x = 0; x < 6; x++)
        sheet.fill(y * 3 + Math.floor(x / 2), (y * 6 + x) * 4, (y * 6 + x + 1) * 4);
    }
    const cells = cellsOf(sheet, 6, { width: 2, height: 1, columns: 3, count: 5 });
    expect(cells.map((c) => [...new Set(c)])).toEqual([[0], [1], [2], [3], [4]]);
  });
});
