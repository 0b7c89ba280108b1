import type { WebGLRenderer } from 'three';
import { flippedRows } from './textures.js';

/** The drawing buffer's pixels: RGBA, rows bottom to top (as `readPixels` gives them). */
export interface DrawnPixels {
  pixels: Uint8Array;
  width: number;
  height: number;
}

/**
 * The pixels `renderer` drew last on its canvas, without stalling the page while the GPU draws
 * them: call it in the task that drew (the drawing buffer is cleared once the page is
 * composited). The GPU copies them into a buffer behind the draw; the promise resolves once a
 * fence says the copy is done, polled every `interval` ms, so the page's thread runs other work
 * meanwhile (a batch builds its next picture). Premultiplied where the context is.
 * @throws (rejects) when the context is lost or the fence fails
 */
export function readDrawnPixels(renderer: WebGLRenderer, interval = 1): Promise<DrawnPixels> {
  const gl = renderer.getContext() as WebGL2RenderingContext;
  const width = gl.drawingBufferWidth;
  const height = gl.drawingBufferHeight;
  const buffer = gl.createBuffer();
  gl.bindBuffer(gl.PIXEL_PACK_BUFFER, buffer);
  gl.bufferData(gl.PIXEL_PACK_BUFFER, width * height * 4, gl.STREAM_READ);
  // From the default framebuffer, which drawing to the canvas left bound for reading too.
  gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, 0);
  gl.bindBuffer(gl.PIXEL_PACK_BUFFER, null);
  const sync = gl.fenceSync(gl.SYNC_GPU_COMMANDS_COMPLETE, 0);
  gl.flush();
  const free = () => {
    if (sync) gl.deleteSync(sync);
    gl.deleteBuffer(buffer);
  };
  return new Promise<DrawnPixels>((resolve, reject) => {
    const poll = () => {
      // WebGL allows no wait here (its timeout limit is 0): a fence signals between tasks.
      const status = sync ? gl.clientWaitSync(sync, 0, 0) : gl.WAIT_FAILED;
      if (status === gl.TIMEOUT_EXPIRED && !gl.isContextLost()) {
        setTimeout(poll, interval);
        return;
      }
      if (status === gl.WAIT_FAILED || gl.isContextLost()) {
        free();
        reject(new Error('the GPU did not hand back the picture (the WebGL context was lost)'));
        return;
      }
      const pixels = new Uint8Array(width * height * 4);
      gl.bindBuffer(gl.PIXEL_PACK_BUFFER, buffer);
      gl.getBufferSubData(gl.PIXEL_PACK_BUFFER, 0, pixels);
      gl.bindBuffer(gl.PIXEL_PACK_BUFFER, null);
      free();
      resolve({ pixels, width, height });
    };
    setTimeout(poll, interval);
  });
}

/** `drawn`'s rows top to bottom, as an image's (ImageData, a PNG) are. */
export function topDown(drawn: DrawnPixels): Uint8ClampedArray<ArrayBuffer> {
  return new Uint8ClampedArray(flippedRows(drawn.pixels, drawn.width, drawn.height).buffer);
}
