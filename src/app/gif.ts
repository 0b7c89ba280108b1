/**
 * Animated GIFs of a sheet's cells, with gifenc (pure JavaScript, no native code), made by the
 * page (a chunk of its own, loaded for the first turntable): the package brings a web app no
 * image encoder, and the command gets the GIF's bytes as it gets the sheet's. GIF rather
 * than APNG: cel shading draws a few flat tones, which a 256-colour palette holds with the
 * outline's antialiasing (a 16-view turntable of 128 px cells: each frame within a few levels of
 * its cell), every browser and chat plays it, and the encoder is fast. Transparent pixels (a
 * transparent background) become the palette's transparent entry.
 */
import { applyPalette, GIFEncoder, quantize } from 'gifenc';

/** One frame's RGBA pixels, rows top to bottom. */
export type RGBA = Uint8Array | Uint8ClampedArray;

/** How the GIF plays. */
export interface GIFOptions {
  /** Milliseconds a frame is shown (GIF keeps hundredths of a second). */
  delay: number;
  /** -1 once, 0 forever (the default), n times. */
  repeat?: number;
}

/** The frames as one looping GIF of `width` x `height`. */
export function encodeGIF(
  frames: readonly RGBA[],
  width: number,
  height: number,
  options: GIFOptions,
): Uint8Array {
  const gif = GIFEncoder();
  for (const rgba of frames) {
    let transparent = false;
    for (let i = 3; i < rgba.length; i += 4) {
      if (rgba[i] < 128) {
        transparent = true;
        break;
      }
    }
    const format = transparent ? 'rgba4444' : 'rgb565';
    const palette = quantize(rgba, 256, transparent ? { format, oneBitAlpha: true } : { format });
    const index = applyPalette(rgba, palette, format);
    const clear = transparent ? palette.findIndex((c) => c[3] === 0) : -1;
    gif.writeFrame(index, width, height, {
      palette,
      delay: options.delay,
      repeat: options.repeat ?? 0,
      ...(clear >= 0 ? { transparent: true, transparentIndex: clear, dispose: 2 } : {}),
    });
  }
  gif.finish();
  return gif.bytes();
}

/** The cells of a sheet's RGBA pixels, left to right, top to bottom: `count` of them. */
export function cellsOf(
  rgba: RGBA,
  sheetWidth: number,
  cell: { width: number; height: number; columns: number; count: number },
): Uint8Array[] {
  const out: Uint8Array[] = [];
  const row = cell.width * 4;
  for (let i = 0; i < cell.count; i++) {
    const x0 = (i % cell.columns) * cell.width;
    const y0 = Math.floor(i / cell.columns) * cell.height;
    const pixels = new Uint8Array(row * cell.height);
    for (let y = 0; y < cell.height; y++) {
      const from = ((y0 + y) * sheetWidth + x0) * 4;
      pixels.set(rgba.subarray(from, from + row), y * row);
    }
    out.push(pixels);
  }
  return out;
}
