/**
 * Sketch mode's own stroke images (the `strokes` setting, or images dropped on the page): each
 * decoded like any texture and made one layer of the stroke texture, in the order given
 * (darkest first).
 */
import type { DataArrayTexture } from 'three';
import type { VFSFile } from '../formats/vfs.js';
import { loadSketch } from '../three/sketch-link.js';
import { decodeImage } from '../three/textures.js';
import { fetchBytes } from './remote.js';

/** Stroke images, in the given order, as one texture array layer each (256 x 256). */
export async function strokeTexture(files: readonly VFSFile[]): Promise<DataArrayTexture> {
  const images = await Promise.all(
    files.map(async (f) => {
      if (!f.read && !f.bytes) throw new Error(`${f.path}: nothing to read`);
      return decodeImage(f.bytes ?? (await f.read!()), f.path);
    }),
  );
  return (await loadSketch()).createSketchTexture(images, 256);
}

/** The stroke images at `urls` (the `strokes` setting), fetched and decoded. */
export function loadStrokes(urls: readonly string[]): Promise<DataArrayTexture> {
  return strokeTexture(urls.map((url) => ({ path: url, read: () => fetchBytes(url) })));
}
