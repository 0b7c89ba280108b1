import {
  DataArrayTexture,
  LinearFilter,
  LinearMipmapLinearFilter,
  RepeatWrapping,
  RGBAFormat,
  SRGBColorSpace,
  UnsignedByteType,
} from 'three';
import {
  generateSketchTextures,
  packSketchLayers,
  type SketchImage,
  type SketchTextureOptions,
} from '../toon/sketch-textures.js';

/**
 * The stroke textures of sketch mode as one texture array, layer k for bucket k (0 darkest), so
 * that a fragment can pick its bucket without a branch per texture. sRGB like any colour map;
 * repeating, since the strokes tile; mipmapped, so screen-size strokes stay grey, not
 * aliased, where the model's uvs shrink them.
 *
 * @param images one per bucket (e.g. from `generateSketchTextures`, or the user's own), resampled
 * to `size` where they differ.
 * @example
 * const strokes = createSketchTexture(generateSketchTextures({ buckets: 4 }));
 */
export function createSketchTexture(
  images: readonly SketchImage[],
  size = images[0]?.width ?? 256,
): DataArrayTexture {
  if (images.length === 0) throw new Error('createSketchTexture: no images');
  const texture = new DataArrayTexture(packSketchLayers(images, size), size, size, images.length);
  texture.format = RGBAFormat;
  texture.type = UnsignedByteType;
  texture.colorSpace = SRGBColorSpace;
  texture.wrapS = RepeatWrapping;
  texture.wrapT = RepeatWrapping;
  texture.magFilter = LinearFilter;
  texture.minFilter = LinearMipmapLinearFilter;
  texture.generateMipmaps = true;
  texture.unpackAlignment = 1;
  texture.name = 'md3-toon sketch strokes';
  texture.needsUpdate = true;
  return texture;
}

/** The default pencil strokes for `buckets` tones, as a texture array. */
export function createDefaultSketchTexture(options: SketchTextureOptions = {}): DataArrayTexture {
  return createSketchTexture(generateSketchTextures(options));
}
