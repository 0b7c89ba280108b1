/**
 * Encodes the page's still pictures as PNG off its main thread: the browser's own encoder
 * (OffscreenCanvas convertToBlob, the same bytes as before), 12 ms a 256 x 256 picture that the
 * main thread spends building the next pick of a batch instead.
 */

import { base64 } from './base64.js';

/** What the page sends: a picture's pixels, rows top to bottom (the buffer is transferred). */
export interface PngJob {
  id: number;
  pixels: Uint8ClampedArray<ArrayBuffer>;
  width: number;
  height: number;
}

/** What this worker answers: the PNG's base64, or why it could not encode. */
export type PngAnswer = { id: number; png: string } | { id: number; error: string };

const scope = globalThis as unknown as {
  addEventListener(type: 'message', listener: (event: MessageEvent<PngJob>) => void): void;
  postMessage(answer: PngAnswer): void;
};

/** Encodes `pixels` as a PNG's bytes, base64. */
async function encode(pixels: Uint8ClampedArray<ArrayBuffer>, width: number, height: number) {
  const canvas = new OffscreenCanvas(width, height);
  // A canvas in this process's memory: an accelerated one (the default) sends the pixels to the
  // GPU process and reads them back to encode them.
  const context = canvas.getContext('2d', { willReadFrequently: true });
  if (!context) throw new Error('no 2D canvas to encode the picture with');
  context.putImageData(new ImageData(pixels, width, height), 0, 0);
  const blob = await canvas.convertToBlob({ type: 'image/png' });
  return base64(new Uint8Array(await blob.arrayBuffer()));
}

// The encoder's first use costs about 120 ms here (its set-up): spent now, while the page loads
// its content, not on the first picture.
void encode(new Uint8ClampedArray(4), 1, 1).catch(() => {});

scope.addEventListener('message', (event) => {
  const { id, pixels, width, height } = event.data;
  encode(pixels, width, height).then(
    (png) => scope.postMessage({ id, png }),
    (error: unknown) =>
      scope.postMessage({ id, error: error instanceof Error ? error.message : String(error) }),
  );
});
