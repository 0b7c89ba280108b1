import type { VFSFile } from './vfs.js';

/**
 * Where a folder the user gives is mounted in the game's file system: from its `models/`
 * segment on when its path has one (`~/q3/baseq3/models/players/sarge` is
 * `models/players/sarge/`), else as a player folder named after it
 * (`~/Downloads/sarge` is `models/players/sarge/`).
 *
 * @param folder - a path with `/` or `\` separators (a disk path, a URL's pathname)
 * @example
 * folderMount('/srv/q3/models/players/sarge/') // 'models/players/sarge/'
 * folderMount('C:\\Downloads\\sarge')          // 'models/players/sarge/'
 */
export function folderMount(folder: string): string {
  const parts = folder.split(/[\\/]+/).filter(Boolean);
  const at = parts.map((p) => p.toLowerCase()).lastIndexOf('models');
  if (at >= 0 && at < parts.length - 1) return `${parts.slice(at).join('/')}/`;
  return `models/players/${parts[parts.length - 1] ?? 'player'}/`;
}

/** Folders at the top of a game folder: a dropped path from one of them on is a game path. */
const GAME_FOLDERS = new Set([
  'models',
  'scripts',
  'textures',
  'gfx',
  'sprites',
  'icons',
  'menu',
  'maps',
  'sound',
  'music',
  'env',
  'levelshots',
  'video',
]);

/**
 * Paths as the game sees them. A game folder (`baseq3/` with its pk3s, .pk3dir folders and loose
 * files) is mounted as the engine mounts it: its `.pk3` files and `.pk3dir` folders as they are
 * (the VirtualFS stacks them by name), and its loose files from their first game folder (models/,
 * scripts/, textures/, ...) on, so `baseq3/models/players/sarge/lower.md3` is
 * `models/players/sarge/lower.md3` over every pack. A dropped player folder (`sarge/lower.md3`,
 * or loose lower/upper/head.md3) goes under `models/players/NAME/`.
 */
export function toGamePaths(files: VFSFile[]): VFSFile[] {
  return files.map((f) => {
    const path = f.path.replace(/\\/g, '/');
    const lower = path.toLowerCase();
    const segments = lower.split('/');
    // Inside a .pk3dir folder: the VirtualFS mounts the folder whole, as a pack.
    if (segments.some((s, i) => i < segments.length - 1 && s.endsWith('.pk3dir'))) return f;
    if (/\.pk3$/i.test(path)) return f;
    const at = segments.findIndex((s, i) => i < segments.length - 1 && GAME_FOLDERS.has(s));
    if (at >= 0) return { ...f, path: path.split('/').slice(at).join('/') };
    const parts = path.split('/');
    const isPart = /^(lower|upper|head)(_\d)?\.md3$|\.skin$|^animation\.cfg$/i;
    if (parts.length === 2) return { ...f, path: `models/players/${parts[0]}/${parts[1]}` };
    if (
      parts.length === 1 &&
      files.some((g) => /^lower\.md3$/i.test(g.path)) &&
      (isPart.test(path) || /\.(tga|jpe?g|png)$/i.test(path))
    ) {
      return { ...f, path: `models/players/dropped/${path}` };
    }
    return f;
  });
}
