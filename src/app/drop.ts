/**
 * Files the user gives the page, by drag and drop (files, several files, whole folders) or the
 * file picker, as VirtualFS files read only when needed.
 */
import { toGamePaths } from '../formats/mount.js';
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
  return toGamePaths(out);
}

/** The picker's files (with `webkitdirectory`, their relative paths). */
export function filesFromList(list: FileList | null): VFSFile[] {
  const files = Array.from(list ?? []).map((f) => vfsFile(f.webkitRelativePath || f.name, f));
  return toGamePaths(files);
}
