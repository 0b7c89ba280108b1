/**
 * Files the user gives the page, by drag and drop (files, several files, whole folders) or the
 * file picker, as VirtualFS files read only when needed.
 */
import type { VFSFile } from '../formats/vfs.js';

/** Called while a big file (a pk3) is read: bytes read so far, of `total`. */
export type ReadProgress = (path: string, loaded: number, total: number) => void;

let progress: ReadProgress | undefined;

/** Where reading progress of big files goes (the page's progress bar). */
export function onReadProgress(callback: ReadProgress | undefined): void {
  progress = callback;
}

/** Files from this size up report their reading progress. */
const PROGRESS_BYTES = 4 * 1024 * 1024;

/** A File as a VirtualFS file at `path` (its bytes are read on demand). */
function vfsFile(path: string, file: File): VFSFile {
  return {
    path,
    read: async () => {
      if (file.size < PROGRESS_BYTES || !progress) return new Uint8Array(await file.arrayBuffer());
      const out = new Uint8Array(file.size);
      const reader = file.stream().getReader();
      let loaded = 0;
      for (;;) {
        const { done, value } = await reader.read();
        if (done) break;
        out.set(value, loaded);
        loaded += value.byteLength;
        progress(path, loaded, file.size);
      }
      return out;
    },
  };
}

/**
 * Every file of a drop, folders walked to the bottom. Chromium hands a directory's entries over
 * in batches (readEntries returns at most 100 at a time): read until it returns none.
 */
export async function filesFromDrop(transfer: DataTransfer): Promise<VFSFile[]> {
  const entries: FileSystemEntry[] = [];
  const loose: File[] = [];
  for (const item of Array.from(transfer.items)) {
    if (item.kind !== 'file') continue;
    const entry = item.webkitGetAsEntry?.();
    if (entry) entries.push(entry);
    else {
      const file = item.getAsFile();
      if (file) loose.push(file);
    }
  }
  if (entries.length === 0 && loose.length === 0) return filesFromList(transfer.files);
  const out: VFSFile[] = loose.map((f) => vfsFile(f.name, f));
  const walk = async (entry: FileSystemEntry, prefix: string): Promise<void> => {
    if (entry.isFile) {
      const file = await new Promise<File>((resolve, reject) =>
        (entry as FileSystemFileEntry).file(resolve, reject),
      );
      out.push(vfsFile(prefix + entry.name, file));
      return;
    }
    if (!entry.isDirectory) return;
    const reader = (entry as FileSystemDirectoryEntry).createReader();
    for (;;) {
      const batch = await new Promise<FileSystemEntry[]>((resolve, reject) =>
        reader.readEntries(resolve, reject),
      );
      if (batch.length === 0) break;
      for (const child of batch) await walk(child, `${prefix}${entry.name}/`);
    }
  };
  for (const entry of entries) await walk(entry, '');
  return mountPlayerFolders(out);
}

/** The picker's files (with `webkitdirectory`, their relative paths). */
export function filesFromList(list: FileList | null): VFSFile[] {
  const files = Array.from(list ?? []).map((f) => vfsFile(f.webkitRelativePath || f.name, f));
  return mountPlayerFolders(files);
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
export function mountPlayerFolders(files: VFSFile[]): VFSFile[] {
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
