/**
 * A picture of a scene as an image file: drawn again offscreen at the size asked for (so it is
 * not limited to, or blurred from, what is on screen), optionally with a transparent background.
 */
import {
  type Camera,
  type PerspectiveCamera,
  type Scene,
  SRGBColorSpace,
  type WebGLRenderer,
  WebGLRenderTarget,
} from 'three';

export interface SnapshotOptions {
  /** Size in pixels (default 1024 x 768 when not given by the caller). */
  width?: number;
  height?: number;
  /** Leave the background out (alpha 0 where nothing was drawn). */
  transparent?: boolean;
  /** `image/png` (default), `image/jpeg` or `image/webp`. */
  type?: string;
  /** JPEG and WebP quality, 0..1. */
  quality?: number;
}

/** Largest side of a snapshot: past this most GPUs refuse the render target. */
export const MAX_SNAPSHOT_SIZE = 8192;

/**
 * `width` x `height` rounded to whole pixels, for an offscreen picture.
 * @throws RangeError (`what: width 0 is not in 1..8192`) for a side outside 1..8192
 */
export function pictureSize(width: number, height: number, what: string): [number, number] {
  const w = Math.round(width);
  const h = Math.round(height);
  for (const [name, v] of [
    ['width', w],
    ['height', h],
  ] as const) {
    if (!(v >= 1 && v <= MAX_SNAPSHOT_SIZE)) {
      throw new RangeError(`${what}: ${name} ${v} is not in 1..${MAX_SNAPSHOT_SIZE}`);
    }
  }
  return [w, h];
}

/**
 * Runs `body` with a perspective `camera`'s aspect set to `aspect` (its projection updated),
 * then puts the camera's own back; any other camera runs `body` as it is.
 */
export function withAspect<T>(camera: Camera, aspect: number, body: () => T): T {
  const perspective = 'isPerspectiveCamera' in camera ? (camera as PerspectiveCamera) : undefined;
  const own = perspective?.aspect;
  try {
    if (perspective) {
      perspective.aspect = aspect;
      perspective.updateProjectionMatrix();
    }
    return body();
  } finally {
    if (perspective && own !== undefined) {
      perspective.aspect = own;
      perspective.updateProjectionMatrix();
    }
  }
}

/**
 * RGBA drawn over transparent black holds colour times alpha (the blending and the multisample
 * resolve both weigh colour by coverage), while ImageData and PNG want colour alone: divided
 * back, so that an antialiased edge keeps its colour instead of darkening towards black.
 */
export function unpremultiply(pixels: Uint8Array | Uint8ClampedArray): void {
  for (let i = 0; i < pixels.length; i += 4) {
    const a = pixels[i + 3];
    if (a === 0 || a === 255) continue;
    for (let c = i; c < i + 3; c++) pixels[c] = Math.min(255, Math.round((pixels[c] * 255) / a));
  }
}

/**
 * Draws `scene` from `camera` into a `width` x `height` multisampled target and encodes it.
 * The camera's aspect is the picture's while it draws, then restored, as are the renderer's
 * target and clear colour and the scene's background.
 *
 * @throws RangeError for a size that is not a whole number in 1..8192
 */
export async function renderToBlob(
  renderer: WebGLRenderer,
  scene: Scene,
  camera: PerspectiveCamera | Camera,
  options: SnapshotOptions & { width: number; height: number },
): Promise<Blob> {
  const [w, h] = pictureSize(options.width, options.height, 'snapshot');
  const transparent = options.transparent ?? false;
  const target = new WebGLRenderTarget(w, h, { samples: 4, colorSpace: SRGBColorSpace });
  const background = scene.background;
  const perspective = 'isPerspectiveCamera' in camera ? (camera as PerspectiveCamera) : undefined;
  const aspect = perspective?.aspect;
  const previousTarget = renderer.getRenderTarget();
  const clearAlpha = renderer.getClearAlpha();
  try {
    if (transparent) scene.background = null;
    if (perspective) {
      perspective.aspect = w / h;
      perspective.updateProjectionMatrix();
    }
    renderer.setRenderTarget(target);
    renderer.setClearColor(0x000000, transparent ? 0 : 1);
    renderer.clear();
    renderer.render(scene, camera);
    const pixels = new Uint8Array(w * h * 4);
    renderer.readRenderTargetPixels(target, 0, 0, w, h, pixels);
    if (transparent) unpremultiply(pixels);
    const out = new OffscreenCanvas(w, h);
    const context = out.getContext('2d');
    if (!context) throw new Error('snapshot: no 2D canvas context');
    const image = context.createImageData(w, h);
    // WebGL rows run bottom to top.
    for (let y = 0; y < h; y++) {
      image.data.set(pixels.subarray((h - 1 - y) * w * 4, (h - y) * w * 4), y * w * 4);
    }
    context.putImageData(image, 0, 0);
    return await out.convertToBlob({
      type: options.type ?? 'image/png',
      ...(options.quality === undefined ? {} : { quality: options.quality }),
    });
  } finally {
    renderer.setRenderTarget(previousTarget);
    renderer.setClearColor(0x000000, clearAlpha);
    scene.background = background;
    if (perspective && aspect !== undefined) {
      perspective.aspect = aspect;
      perspective.updateProjectionMatrix();
    }
    target.dispose();
  }
}
