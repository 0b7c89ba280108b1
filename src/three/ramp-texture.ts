import {
  ClampToEdgeWrapping,
  DataTexture,
  NearestFilter,
  RGBAFormat,
  SRGBColorSpace,
  UnsignedByteType,
} from 'three';

/**
 * The cel ramp as a `size`×1 texture. The texels from `buildRamp` are sRGB-encoded, so the
 * texture is `SRGBColorSpace` (WebGL2 `SRGB8_ALPHA8`): the GPU decodes to linear on fetch, as for
 * any colour map. Nearest filtering on both axes gives the hard edge between tones; clamp to edge
 * sends coordinates outside [0, 1] to the end tones; no mipmaps, which would blend tones.
 *
 * @example
 * const ramp = createRampTexture(buildRamp(color), RAMP_DEFAULTS.size);
 * @throws RangeError when `texels` is not `4 * size` bytes.
 */
export function createRampTexture(texels: Uint8Array, size: number): DataTexture {
  if (texels.length !== size * 4) {
    throw new RangeError(`createRampTexture: ${texels.length} bytes for ${size} RGBA texels`);
  }
  const texture = new DataTexture(
    texels.slice(),
    size,
    1,
    RGBAFormat,
    UnsignedByteType,
    undefined,
    ClampToEdgeWrapping,
    ClampToEdgeWrapping,
    NearestFilter,
    NearestFilter,
    1,
    SRGBColorSpace,
  );
  texture.generateMipmaps = false;
  texture.flipY = false;
  texture.unpackAlignment = 1;
  texture.name = 'md3-toon ramp';
  texture.needsUpdate = true;
  return texture;
}

/**
 * Copies new texels into a ramp texture, marking it for upload only when a byte changed.
 *
 * @returns whether the texture changed.
 * @throws RangeError when `texels` differs in length from the texture's data (make a new texture
 * to change its size).
 */
export function updateRampTexture(texture: DataTexture, texels: Uint8Array): boolean {
  const data = texture.image.data;
  if (!(data instanceof Uint8Array) || data.length !== texels.length) {
    throw new RangeError(
      `updateRampTexture: ${texels.length} bytes for a texture of ${data?.length ?? 0}`,
    );
  }
  let changed = false;
  for (let i = 0; i < texels.length; i++) {
    if (data[i] !== texels[i]) {
      changed = true;
      break;
    }
  }
  if (!changed) return false;
  data.set(texels);
  texture.needsUpdate = true;
  return true;
}
