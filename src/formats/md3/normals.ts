/**
 * MD3 normal codes: a uint16 whose high byte is the latitude and low byte the longitude, each a
 * 1/256 turn.
 *
 * The engine decodes them through its sine table (`tr.sinTable`, 1024 entries, filled in
 * `R_Init` as sin(i * 360 / 1023 degrees): the table's step is 1/1023 of a turn, not 1/1024) and
 * multiplies in float:
 *   x = cos(lat) * sin(lng), y = sin(lat) * sin(lng), z = cos(lng)
 * with cos(a) read as sinTable[(a + 256) & 1023] (renderergl1 `LerpMeshVertexes`, renderergl2
 * `R_LoadMD3`). We reproduce that to the bit, so shading matches the game.
 */

const FUNCTABLE_SIZE = 1024;
const FUNCTABLE_MASK = FUNCTABLE_SIZE - 1;

let sinTable: Float32Array | undefined;
let byteTables: NormalTables | undefined;

function engineSinTable(): Float32Array {
  if (sinTable === undefined) {
    sinTable = new Float32Array(FUNCTABLE_SIZE);
    for (let i = 0; i < FUNCTABLE_SIZE; i++) {
      // C: sin(DEG2RAD(i * 360.0f / (float)(FUNCTABLE_SIZE - 1))), the division in float.
      const degrees = Math.fround(Math.fround(i * 360) / (FUNCTABLE_SIZE - 1));
      sinTable[i] = Math.sin((degrees * Math.PI) / 180);
    }
  }
  return sinTable;
}

/**
 * The engine's sine and cosine of a lat or lng byte (256 entries each, 4 KiB: stays in L1).
 * Float64 holding the float table's exact values: loads need no conversion, and a product of two
 * floats is exact in double, so rounding it to float on store gives the engine's float product.
 */
export interface NormalTables {
  sin: Float64Array;
  cos: Float64Array;
}

/**
 * Per-byte tables: x = cos[lat] * sin[lng], y = sin[lat] * sin[lng], z = cos[lng]. The product
 * of two floats rounded to float (as a Float32Array store does) is exactly the engine's float
 * multiplication, so this matches it to the bit. A 65536-entry table of decoded normals was
 * measured slower: at 768 KiB it misses the cache on every vertex.
 */
export function normalTables(): NormalTables {
  if (byteTables === undefined) {
    const table = engineSinTable();
    const sin = new Float64Array(256);
    const cos = new Float64Array(256);
    for (let b = 0; b < 256; b++) {
      const a = b * (FUNCTABLE_SIZE / 256);
      sin[b] = table[a];
      cos[b] = table[(a + FUNCTABLE_SIZE / 4) & FUNCTABLE_MASK];
    }
    byteTables = { sin, cos };
  }
  return byteTables;
}

/** Decodes one normal code as the engine does. */
export function decodeNormal(code: number): [number, number, number] {
  const { sin, cos } = normalTables();
  const lat = (code >> 8) & 0xff;
  const lng = code & 0xff;
  return [Math.fround(cos[lat] * sin[lng]), Math.fround(sin[lat] * sin[lng]), cos[lng]];
}

/**
 * Encodes a normal (need not be unit length) as the nearest lat/lng code. Exact poles map to
 * the codes the Quake 3 tools write: 0 for +Z, lng 128 for -Z.
 */
export function encodeNormal(x: number, y: number, z: number): number {
  const length = Math.hypot(x, y, z);
  if (!(length > 0)) return 0;
  x /= length;
  y /= length;
  z /= length;
  if (x === 0 && y === 0) return z > 0 ? 0 : 128;
  const turn = 256 / (2 * Math.PI);
  const lat = Math.round(Math.atan2(y, x) * turn) & 0xff;
  const lng = Math.round(Math.acos(Math.max(-1, Math.min(1, z))) * turn) & 0xff;
  return (lat << 8) | lng;
}
