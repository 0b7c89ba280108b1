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
