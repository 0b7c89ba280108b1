/**
 * The outline-quality measurement of the browser spec (tests/browser/outline-metrics.ts) on
 * synthetic pictures whose answers are known: a disc with a ring of ink around it, perfect or
 * spiked, broken or thin.
 */
import { describe, expect, it } from 'vitest';
import { edt, metricsPicture, outlineMetrics } from '../browser/outline-metrics.js';

const W = 120;
const H = 100;

/** Distance from pixel (x, y)'s centre to the nearest set pixel's centre, by trying them all. */
function bruteForce(mask: Uint8Array, w: number, h: number): Float64Array {
  const set: [number, number][] = [];
  for (let y = 0; y < h; y++) for (let x = 0; x < w; x++) if (mask[y * w + x]) set.push([x, y]);
  const out = new Float64Array(w * h);
  for (let y = 0; y < h; y++) {
    for (let x = 0; x < w; x++) {
      let best = Infinity;
      for (const [sx, sy] of set) best = Math.min(best, (sx - x) ** 2 + (sy - y) ** 2);
      out[y * w + x] = Math.sqrt(best);
    }
  }
  return out;
}

/** A seeded generator (mulberry32), for masks that are the same on every run. */
function random(seed: number): () => number {
  return () => {
    seed = (seed + 0x6d2b79f5) | 0;
    let t = seed;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 0x1_0000_0000;
  };
}

function disc(cx: number, cy: number, r: number, w = W, h = H): Uint8Array {
  const mask = new Uint8Array(w * h);
  for (let y = 0; y < h; y++) {
    for (let x = 0; x < w; x++) if ((x - cx) ** 2 + (y - cy) ** 2 <= r * r) mask[y * w + x] = 1;
  }
  return mask;
}

/**
 * The outlined picture's coverage: the model plus every pixel outside it whose distance s from
 * the silhouette (d - 0.5, as the measurement has it) is at most k: a perfect outline k wide.
 */
function ring(model: Uint8Array, k: number, w = W, h = H): Uint8Array {
  const d = edt(model, w, h);
  const out = new Uint8Array(w * h);
  for (let i = 0; i < w * h; i++) out[i] = model[i] || d[i] - 0.5 <= k ? 1 : 0;
  return out;
}

/** RGBA bytes of a mask: opaque where set, transparent elsewhere (as a snapshot is). */
function rgba(mask: Uint8Array): Uint8Array {
  const out = new Uint8Array(mask.length * 4);
  for (let i = 0; i < mask.length; i++) out.set(mask[i] ? [255, 0, 255, 255] : [0, 0, 0, 0], i * 4);
  return out;
}

describe('edt', () => {
  it('is the exact Euclidean distance to the nearest set pixel (random masks)', () => {
    const next = random(7);
    for (const [w, h, density] of [
      [37, 23, 0.02],
      [23, 37, 0.2],
      [40, 40, 0.001],
      [1, 30, 0.1],
      [30, 1, 0.1],
      [31, 29, 0.6],
    ] as const) {
      const mask = new Uint8Array(w * h);
      for (let i = 0; i < mask.length; i++) mask[i] = next() < density ? 1 : 0;
      mask[Math.floor(next() * mask.length)] = 1;
      const expected = bruteForce(mask, w, h);
      const got = edt(mask, w, h);
      for (let i = 0; i < mask.length; i++) {
        expect(got[i], `${w}x${h} pixel ${i}`).toBeCloseTo(expected[i], 9);
      }
    }
  });

  it('is exact off the axes: one pixel set, distances are hypotenuses', () => {
    const mask = new Uint8Array(10 * 10);
    mask[2 * 10 + 3] = 1;
    const d = edt(mask, 10, 10);
    expect(d[2 * 10 + 3]).toBe(0);
    expect(d[6 * 10 + 6]).toBeCloseTo(5, 12);
    expect(d[3 * 10 + 4]).toBeCloseTo(Math.SQRT2, 12);
    expect(d[9 * 10 + 0]).toBeCloseTo(Math.hypot(3, 7), 12);
  });

  it('is Infinity everywhere for an empty set, and refuses a mask of the wrong size', () => {
    expect([...edt(new Uint8Array(12), 4, 3)].every((v) => v === Infinity)).toBe(true);
    expect(() => edt(new Uint8Array(11), 4, 3)).toThrow(RangeError);
  });
});

describe('outlineMetrics', () => {
  const model = disc(60, 50, 30);

  it('a perfect ring of width k: P1 = 1, P2 = 0, P3 = 1, ink within k of the silhouette', () => {
    for (const k of [1, 3, 6, 12]) {
      const m = outlineMetrics({
        bare: model,
        outlined: ring(model, k),
        width: W,
        height: H,
        deviceWidth: k,
      });
      expect(m.p1, `k ${k}`).toBe(1);
      expect(m.p2, `k ${k}`).toBe(0);
      if (k === 1) {
        // No outside pixel is within Wd - 1 = 0 of the silhouette (the nearest is at 0.5).
        expect(m.p3).toBeNull();
        expect(m.counts.near).toBe(0);
      } else {
        expect(m.p3, `k ${k}`).toBe(1);
        expect(m.counts.near).toBeGreaterThan(0);
      }
      expect(m.counts.boundary).toBeGreaterThan(100);
      expect(m.counts.boundaryInked).toBe(m.counts.boundary);
      expect(m.counts.ink).toBeGreaterThan(0);
      expect(m.p99InkDistance).toBeLessThanOrEqual(k);
      expect(m.maxInkDistance).toBeLessThanOrEqual(k);
      expect(m.meanInkDistance).toBeGreaterThan(0);
      expect(m.meanInkDistance).toBeLessThan(k);
      expect(m.uninked).toEqual([]);
      expect(m.far).toEqual([]);
    }
  });

  it('reads alpha from RGBA bytes as it reads a 0/1 mask', () => {
    const outlined = ring(model, 3);
    const fromMask = outlineMetrics({ bare: model, outlined, width: W, height: H, deviceWidth: 3 });
    const fromRGBA = outlineMetrics({
      bare: rgba(model),
      outlined: rgba(outlined),
      width: W,
      height: H,
      deviceWidth: 3,
    });
    expect(fromRGBA).toEqual(fromMask);
    // Half transparent is not drawn.
    const faint = rgba(outlined);
    for (let i = 3; i < faint.length; i += 4) if (faint[i] && !model[(i - 3) / 4]) faint[i] = 127;
    const none = outlineMetrics({
      bare: rgba(model),
      outlined: faint,
      width: W,
      height: H,
      deviceWidth: 3,
    });
    expect(none.counts.ink).toBe(0);
    expect(none.p1).toBe(0);
  });

  it('spikes past the ends of edges fail P2, and nothing else', () => {
    const outlined = ring(model, 3);
    // Eight spikes 2 px wide reaching 20 px out, at the disc's diagonals and axes.
    let spikePixels = 0;
    for (let a = 0; a < 8; a++) {
      const ux = Math.cos((a * Math.PI) / 4);
      const uy = Math.sin((a * Math.PI) / 4);
      for (let t = 31; t <= 52; t += 0.25) {
        for (const o of [-0.5, 0.5]) {
          const x = Math.round(60 + ux * t - uy * o);
          const y = Math.round(50 + uy * t + ux * o);
          if (x < 0 || y < 0 || x >= W || y >= H) continue;
          if (!outlined[y * W + x]) spikePixels++;
          outlined[y * W + x] = 1;
        }
      }
    }
    const m = outlineMetrics({ bare: model, outlined, width: W, height: H, deviceWidth: 3 });
    expect(m.p1).toBe(1);
    expect(m.p3).toBe(1);
    expect(m.counts.inkFar).toBeGreaterThan(spikePixels / 2);
    expect(m.p2).toBeGreaterThan(0.01);
    expect(m.p99InkDistance).toBeGreaterThan(4.5);
    expect(m.far.length).toBe(20);
    for (const [, , s] of m.far) expect(s).toBeGreaterThan(4.5);
  });

  it('a few stray pixels far away stay under P2 = 1%', () => {
    const outlined = ring(model, 3);
    const ink = outlineMetrics({ bare: model, outlined, width: W, height: H, deviceWidth: 3 })
      .counts.ink;
    const stray = Math.floor(ink / 200);
    for (let i = 0; i < stray; i++) outlined[2 * W + 2 + i] = 1;
    const m = outlineMetrics({ bare: model, outlined, width: W, height: H, deviceWidth: 3 });
    expect(m.counts.inkFar).toBe(stray);
    expect(m.p2).toBeGreaterThan(0);
    expect(m.p2).toBeLessThanOrEqual(0.01);
    // Half a percent of the ink is far: the 99th percentile is still in the ring, the largest not.
    expect(m.p99InkDistance).toBeLessThanOrEqual(3);
    expect(m.maxInkDistance).toBeGreaterThan(20);
  });

  it('a gap in the ring fails P1 (and P3), by the share of the boundary it leaves bare', () => {
    const outlined = ring(model, 6);
    // Leave a wedge of 45 degrees (an eighth) of the ring out.
    for (let y = 0; y < H; y++) {
      for (let x = 0; x < W; x++) {
        const angle = Math.atan2(y - 50, x - 60);
        if (!model[y * W + x] && angle >= 0 && angle < Math.PI / 4) outlined[y * W + x] = 0;
      }
    }
    const m = outlineMetrics({ bare: model, outlined, width: W, height: H, deviceWidth: 6 });
    expect(m.p1).toBeLessThan(0.9);
    expect(m.p1).toBeGreaterThan(0.85);
    expect(m.counts.boundary - m.counts.boundaryInked).toBeGreaterThan(10);
    expect(m.uninked.length).toBeGreaterThan(10);
    for (const [x, y] of m.uninked) {
      expect(model[y * W + x]).toBe(1);
      const angle = Math.atan2(y - 50, x - 60);
      expect(angle).toBeGreaterThanOrEqual(-0.05);
      expect(angle).toBeLessThan(Math.PI / 4 + 0.05);
    }
    expect(m.p2).toBe(0);
    expect(m.p3).toBeLessThan(0.95);
  });

  it('a one-pixel hole in the ring is still inked beside every boundary pixel (8-neighbours)', () => {
    const outlined = ring(model, 3);
    // The pixel right of the disc's rightmost column, on its middle row.
    outlined[50 * W + 91] = 0;
    const m = outlineMetrics({ bare: model, outlined, width: W, height: H, deviceWidth: 3 });
    expect(m.p1).toBe(1);
    expect(m.p3).toBeLessThan(1);
  });

  it('a ring thinner than asked fails P3, keeping P1 and P2', () => {
    const m = outlineMetrics({
      bare: model,
      outlined: ring(model, 2),
      width: W,
      height: H,
      deviceWidth: 6,
    });
    expect(m.p1).toBe(1);
    expect(m.p2).toBe(0);
    expect(m.p3).toBeLessThan(0.95);
    // Of the band within 5 px, the inner 2 px is inked: a little under half.
    expect(m.p3).toBeGreaterThan(0.3);
    expect(m.p3).toBeLessThan(0.5);
  });

  it('a ring wider than asked fails P2', () => {
    const m = outlineMetrics({
      bare: model,
      outlined: ring(model, 6),
      width: W,
      height: H,
      deviceWidth: 3,
    });
    expect(m.p1).toBe(1);
    expect(m.p3).toBe(1);
    expect(m.p2).toBeGreaterThan(0.2);
  });

  it("no outline at all: P1 = 0, P3 = 0, no ink; the model on the picture's border is not boundary", () => {
    const m = outlineMetrics({ bare: model, outlined: model, width: W, height: H, deviceWidth: 3 });
    expect(m.p1).toBe(0);
    expect(m.p3).toBe(0);
    expect(m.counts.ink).toBe(0);
    expect(m.p2).toBe(0);
    expect(Number.isNaN(m.meanInkDistance)).toBe(true);
    // A model filling the picture has no boundary (its pixels on the border are left out).
    const full = new Uint8Array(W * H).fill(1);
    const f = outlineMetrics({ bare: full, outlined: full, width: W, height: H, deviceWidth: 3 });
    expect(f.counts.boundary).toBe(0);
    expect(f.p1).toBe(1);
    // A half plane touching the border: only its inner edge is boundary.
    const half = new Uint8Array(W * H);
    for (let y = 0; y < H; y++) for (let x = 0; x < W / 2; x++) half[y * W + x] = 1;
    const h = outlineMetrics({ bare: half, outlined: half, width: W, height: H, deviceWidth: 3 });
    expect(h.counts.boundary).toBe(H - 2);
  });

  it('refuses pictures of the wrong size', () => {
    expect(() =>
      outlineMetrics({
        bare: model,
        outlined: new Uint8Array(5),
        width: W,
        height: H,
        deviceWidth: 3,
      }),
    ).toThrow(RangeError);
  });

  it('paints a picture of the measurement: misses in red, far ink in yellow', () => {
    const outlined = ring(model, 3);
    outlined[2 * W + 2] = 1;
    for (let y = 0; y < H; y++)
      for (let x = 85; x < W; x++) if (!model[y * W + x]) outlined[y * W + x] = 0;
    const p = metricsPicture({ bare: model, outlined, width: W, height: H, deviceWidth: 3 });
    const at = (x: number, y: number) => [...p.subarray((y * W + x) * 4, (y * W + x) * 4 + 4)];
    expect(at(2, 2)).toEqual([255, 255, 0, 255]);
    expect(at(90, 50)).toEqual([255, 0, 0, 255]);
    expect(at(60, 50)).toEqual([128, 128, 128, 255]);
    expect(at(29, 50)).toEqual([255, 0, 255, 255]);
    expect(at(92, 50)).toEqual([0, 64, 255, 255]);
    expect(at(119, 0)).toEqual([0, 0, 0, 0]);
  });
});
