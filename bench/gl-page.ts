/**
 * What the benchmark pages that draw into one canvas share: a renderer of a fixed size on a grey
 * background, the 1-pixel read that waits for SwiftShader to finish a frame, the count of pixels
 * a frame drew, and what the context is.
 */
import { WebGLRenderer } from 'three';

/** The clear colour, 0x808080: a pixel of any other colour was drawn. */
const GREY = 0x80;

export function benchRenderer(
  canvas: HTMLCanvasElement,
  options: { width: number; height: number; antialias: boolean },
) {
  const renderer = new WebGLRenderer({ canvas, antialias: options.antialias });
  renderer.setPixelRatio(1);
  renderer.setSize(options.width, options.height);
  renderer.setClearColor((GREY << 16) | (GREY << 8) | GREY);
  const gl = renderer.getContext() as WebGL2RenderingContext;
  const pixel = new Uint8Array(4);
  const all = new Uint8Array(options.width * options.height * 4);
  const debug = gl.getExtension('WEBGL_debug_renderer_info');
  return {
    renderer,
    gl,
    /** Waits for the frame to be drawn: a 1-pixel readPixels. */
    finish: () => gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel),
    /** Pixels of the last frame not of the clear colour (read in the same task as the draw). */
    coveredPixels: (): number => {
      gl.readPixels(0, 0, options.width, options.height, gl.RGBA, gl.UNSIGNED_BYTE, all);
      let n = 0;
      for (let i = 0; i < all.length; i += 4) {
        if (all[i] !== GREY || all[i + 1] !== GREY || all[i + 2] !== GREY) n++;
      }
      return n;
    },
    webgl: {
      renderer: debug ? String(gl.getParameter(debug.UNMASKED_RENDERER_WEBGL)) : 'unknown',
      version: String(gl.getParameter(gl.VERSION)),
    },
  };
}
