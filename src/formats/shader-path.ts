/**
 * Quake 3 paths as the engine compares them, and the image files it tries for a shader name
 * that no .shader script defines.
 */
import { asciiLower, MAX_QPATH } from './q3.js';

/**
 * The image formats renderergl1 knows, in its order of preference (the `imageLoaders` table in
 * code/renderergl1/tr_image.c; renderergl2 puts png first). pvr is ioquake3's 2025 addition.
 */
export const IMAGE_EXTENSIONS = ['tga', 'jpg', 'jpeg', 'png', 'pcx', 'bmp', 'pvr'] as const;

/**
 * The form of a path the engine's file lookup treats as equal to it (FS_FilenameCompare and
 * FS_FOpenFileRead in code/qcommon/files.c): ASCII-lowercased, "\" turned into "/", and one
 * leading slash removed. Only one: the engine strips one, so "//x" stays "/x" and finds nothing.
 *
 * @example
 * normalizeQ3Path('\\Models\\Players\\Sarge\\Band.TGA') // 'models/players/sarge/band.tga'
 */
export function normalizeQ3Path(path: string): string {
  const p = asciiLower(path).replaceAll('\\', '/');
  return p.startsWith('/') ? p.slice(1) : p;
}

/**
 * False for a path the engine refuses to open at all: one containing ".." or "::"
 * (FS_FOpenFileRead).
 */
export function isLoadableQ3Path(path: string): boolean {
  return !path.includes('..') && !path.includes('::');
}

/** The index of the dot that starts the extension (COM_GetExtension's rule), or -1. */
function extensionDot(path: string): number {
  const dot = path.lastIndexOf('.');
  return dot >= 0 && dot > path.lastIndexOf('/') ? dot : -1;
}

/**
 * The image paths the engine tries, in order, for a shader name with no .shader script
 * (R_FindShader, then R_LoadImage in code/renderergl1/tr_image.c), normalised with
 * {@link normalizeQ3Path}. A name whose extension is one of {@link IMAGE_EXTENSIONS} is tried as
 * given, then with each other extension in place of its own; any other name (no extension, an
 * unknown one such as ".v2", or a bare trailing dot) gets each extension appended, keeping the
 * unknown one. Names of 64 characters or more are cut to 63 first, as the engine does. '' gives
 * [] (the engine's default shader). Filter the list for the formats a caller can decode: the
 * order stays the engine's.
 *
 * @example
 * imageCandidates('models\\players\\sarge\\band.jpg')
 * // ['models/players/sarge/band.jpg', 'models/players/sarge/band.tga',
 * //  'models/players/sarge/band.jpeg', 'models/players/sarge/band.png', ...]
 */
export function imageCandidates(shaderName: string): string[] {
  if (shaderName === '') return [];
  // Backslashes become slashes before the extension test: COM_GetExtension looks only for "/",
  // but a known extension never contains either, so the result is the same.
  const name = shaderName.replaceAll('\\', '/');
  const local = name.slice(0, MAX_QPATH - 1);
  const dot = extensionDot(local);
  const known =
    dot >= 0 ? IMAGE_EXTENSIONS.findIndex((ext) => ext === asciiLower(local.slice(dot + 1))) : -1;
  if (known < 0) return IMAGE_EXTENSIONS.map((ext) => normalizeQ3Path(`${local}.${ext}`));

  // On failure the engine strips the extension from the original name, not the truncated copy.
  const strippedDot = extensionDot(name);
  const base = (strippedDot >= 0 ? name.slice(0, strippedDot) : name).slice(0, MAX_QPATH - 1);
  const candidates = [normalizeQ3Path(local)];
  IMAGE_EXTENSIONS.forEach((ext, i) => {
    if (i !== known) candidates.push(normalizeQ3Path(`${base}.${ext}`));
  });
  return candidates;
}
