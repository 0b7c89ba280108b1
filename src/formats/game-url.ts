/**
 * Quake 3 game paths as URLs: where a model's textures are on a web server. A shader or skin
 * names an image by its path from the game folder (`models/players/sarge/band.tga`); over HTTP
 * that folder is the part of the model's URL above its `models/`, or, for a model with no
 * `models/` in its URL, the model's own folder (where the image is looked for by file name).
 */
import { imageCandidates, isLoadableQ3Path } from './shader-path.js';

/** The game folder above the URL's `models/`, when it has one (`pathname`: decoded). */
export function gameRoot(url: URL, pathname = decodeURIComponent(url.pathname)): URL | undefined {
  const at = pathname.toLowerCase().lastIndexOf('/models/');
  if (at < 0) return undefined;
  return new URL(pathname.slice(0, at + 1), url);
}

/**
 * True for a name from a file (a shader or a skin's path, "/" for "\\", one leading slash
 * dropped) that could name a file of the content: a game path, never a URL. Not when the engine
 * would refuse it (`..`, `::`) or find nothing (a drive letter or other `:`, an empty segment such
 * as a second leading slash); not with a `%` (no escapes: the name is the file's own).
 */
export function isFetchableGamePath(path: string): boolean {
  if (path === '' || !isLoadableQ3Path(path) || /[:%?#]/.test(path)) return false;
  for (let i = 0; i < path.length; i++) if (path.charCodeAt(i) < 0x20) return false;
  return !path.split('/').some((segment) => segment === '' || segment === '.');
}

/** The URL of a game path below `base`, its segments escaped; undefined if it is not below. */
export function below(base: URL, path: string): string | undefined {
  const url = new URL(path.split('/').map(encodeURIComponent).join('/'), base);
  return url.origin === base.origin && url.pathname.startsWith(base.pathname)
    ? url.href
    : undefined;
}

/**
 * The files to try, in the engine's order, for the image a shader name (as written in a file)
 * names: its own extension, then the others the engine tries (tga, jpg, png), each with the
 * name's own case (servers are case-sensitive), as paths from the game folder. Empty for a name
 * that is no fetchable game path.
 */
export function imageFiles(name: string): string[] {
  const written = name.replaceAll('\\', '/').replace(/^\//, '');
  if (!isFetchableGamePath(written)) return [];
  const stem = written.replace(/\.[^./]*$/, '');
  return imageCandidates(written)
    .filter((candidate) => /\.(tga|jpe?g|png)$/i.test(candidate))
    .map((candidate) => `${stem}${candidate.slice(candidate.lastIndexOf('.'))}`);
}

/**
 * A game path as a URL string: below `root` (the game folder: a URL, or a loader's path) when
 * given, else its file name in `folder`; each segment escaped.
 */
export function gameFileURL(file: string, root: string | undefined, folder: string): string {
  const escaped = (path: string) => path.split('/').map(encodeURIComponent).join('/');
  return root === undefined
    ? folder + escaped(file.slice(file.lastIndexOf('/') + 1))
    : root + escaped(file);
}
