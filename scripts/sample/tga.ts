/** Writes an uncompressed 24-bit TGA (type 2), rows bottom-up as the engine reads them. */
export function writeTGA(
  width: number,
  height: number,
  rgbAt: (x: number, y: number) => [number, number, number],
): Uint8Array {
  const out = new Uint8Array(18 + width * height * 3);
  out[2] = 2; // uncompressed true colour
  out[12] = width & 0xff;
  out[13] = width >> 8;
  out[14] = height & 0xff;
  out[15] = height >> 8;
  out[16] = 24;
  let o = 18;
  // Bottom-left origin: the first row stored is the bottom row (y = height - 1 from the top).
  for (let row = height - 1; row >= 0; row--) {
    for (let x = 0; x < width; x++) {
      const [r, g, b] = rgbAt(x, row);
      out[o++] = b;
      out[o++] = g;
      out[o++] = r;
    }
  }
  return out;
}
