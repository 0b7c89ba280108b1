import { fileRecords } from '../formats/md3/records.js';
import type { MD3Surface } from '../formats/md3/types.js';

/**
 * Which original vertices of a surface share a position in every frame. MD3 exporters split
 * vertices at UV seams (and at hard edges); normals, edge lists and outlines crack there unless
 * they work on these welded vertices.
 */
export interface Weld {
  /** Original vertex -> welded id, one per vertex of the surface. */
  remap: Uint32Array;
  /** Number of welded vertices (ids `0 .. count - 1`). */
  count: number;
  /** Welded id -> the lowest-numbered original vertex welded into it. */
  representative: Uint32Array;
}

/**
 * Welds the vertices of `surface` whose positions are equal in every frame.
 *
 * Equality is exact (`===` on the stored floats): MD3 stores positions as int16 multiples of
 * 1/64, so vertices split at a seam decode to identical values, and a tolerance would instead
 * merge vertices that are meant to be apart (lips, eyelids) in some frame. Ids are given in
 * order of first appearance, so welding a surface with no duplicates gives the identity.
 *
 * Runs in O(numVerts * numFrames): one hash per vertex over all its frames, then an
 * open-addressed table; only vertices with equal hashes are compared frame by frame.
 *
 * @example
 * ```ts
 * const { remap, count } = weldSurface(surface);
 * // remap[a] === remap[b] exactly when a and b are at the same place in every frame.
 * ```
 */
export function weldSurface(surface: MD3Surface): Weld {
  const { numVerts, numFrames } = surface;
  // A parsed surface welds on its int16 records (its positions are those times 1/64, so equal
  // alike) and its floats stay undecoded; any other surface on its float positions' bits.
  const records = fileRecords(surface);
  let values: Float32Array | Int16Array;
  let hashes: Uint32Array;
  if (records === undefined) {
    values = surface.positions;
    hashes = hashVertices(floatBits(values), numVerts, numFrames, 3);
  } else {
    values = records;
    hashes = hashVertices(records, numVerts, numFrames, 4);
  }
  const size = records === undefined ? 3 : 4;

  const remap = new Uint32Array(numVerts);
  const representative = new Uint32Array(numVerts);
  let capacity = 16;
  while (capacity < numVerts * 2) capacity *= 2;
  const mask = capacity - 1;
  // Slot -> welded id + 1 (0 = empty).
  const table = new Uint32Array(capacity);
  const stride = numVerts * size;
  const end = numFrames * stride;
  let count = 0;

  for (let v = 0; v < numVerts; v++) {
    const hash = hashes[v];
    let slot = hash & mask;
    let id = -1;
    for (;;) {
      const entry = table[slot];
      if (entry === 0) break;
      const rep = representative[entry - 1];
      if (hashes[rep] === hash && samePositions(values, rep * size, v * size, stride, end)) {
        id = entry - 1;
        break;
      }
      slot = (slot + 1) & mask;
    }
    if (id < 0) {
      id = count++;
      representative[id] = v;
      table[slot] = id + 1;
    }
    remap[v] = id;
  }
  return { remap, count, representative: representative.slice(0, count) };
}

/** The weld that merges nothing: every vertex is its own welded vertex. */
export function identityWeld(numVerts: number): Weld {
  const remap = new Uint32Array(numVerts);
  for (let v = 0; v < numVerts; v++) remap[v] = v;
  return { remap, count: numVerts, representative: remap.slice() };
}

/** The float bits of `positions`, -0 as 0 so that the hash agrees with `===`. */
function floatBits(positions: Float32Array): Uint32Array {
  return new Uint32Array(positions.buffer, positions.byteOffset, positions.length);
}

/**
 * A 32-bit hash of each vertex's x, y, z over all frames, from `words` holding `size` values a
 * vertex (float bits, 3; or the file's records, 4, the normal code skipped). Frames are the
 * outer loop so that memory is read in order (a surface's frames are megabytes on real players).
 */
function hashVertices(
  words: Uint32Array | Int16Array,
  numVerts: number,
  numFrames: number,
  size: number,
): Uint32Array {
  const hashes = new Uint32Array(numVerts).fill(0x9747b28c);
  const skip = size - 3;
  let i = 0;
  for (let f = 0; f < numFrames; f++) {
    for (let v = 0; v < numVerts; v++, i += skip) {
      let h = hashes[v];
      for (let k = 0; k < 3; k++, i++) {
        let word = words[i];
        // -0 === 0: hash them alike so that the hash agrees with the equality used.
        if (word === 0x80000000) word = 0;
        // MurmurHash3's 32-bit block mix.
        word = Math.imul(word, 0xcc9e2d51);
        word = (word << 15) | (word >>> 17);
        word = Math.imul(word, 0x1b873593);
        h ^= word;
        h = (h << 13) | (h >>> 19);
        h = (Math.imul(h, 5) + 0xe6546b64) | 0;
      }
      hashes[v] = h;
    }
  }
  for (let v = 0; v < numVerts; v++) {
    let h = hashes[v];
    h ^= h >>> 16;
    h = Math.imul(h, 0x85ebca6b);
    h ^= h >>> 13;
    h = Math.imul(h, 0xc2b2ae35);
    h ^= h >>> 16;
    hashes[v] = h >>> 0;
  }
  return hashes;
}

function samePositions(
  positions: Float32Array | Int16Array,
  a: number,
  b: number,
  stride: number,
  end: number,
): boolean {
  for (let o = 0; o < end; o += stride) {
    if (
      positions[o + a] !== positions[o + b] ||
      positions[o + a + 1] !== positions[o + b + 1] ||
      positions[o + a + 2] !== positions[o + b + 2]
    ) {
      return false;
    }
  }
  return true;
}
