/**
 * A `.pk3` on disk read as the page reads one over HTTP: its central directory when it is
 * mounted, each entry's bytes only when read. A 457 MB pak0.pk3 then costs its directory and the
 * files a picture uses, not the whole file read into memory first (the 77 MB players pack took
 * 220-300 ms to read whole here, and a game folder reads all of its packs).
 */
import { open, stat } from 'node:fs/promises';
import { PK3Archive } from '../formats/pk3.js';
import type { VirtualFS } from '../formats/vfs.js';
import { InputFileError, readInputFile } from './common.js';

/** Bytes of a file read by ranges: what the page's server answers range requests from. */
export interface FileBody {
  readonly size: number;
  /** Bytes `[start, end)` of the file. */
  read(start: number, end: number): Promise<Uint8Array>;
}

/** The file at `path` as a {@link FileBody}: its size now, its bytes when read. */
export async function fileBody(path: string): Promise<FileBody> {
  return bodyOf(path, (await stat(path)).size);
}

/** The file at `path`, of `size` bytes, read by ranges. */
function bodyOf(path: string, size: number): FileBody {
  return { size, read: (start, end) => readFileRange(path, start, end) };
}

/** Smaller packs are read whole: their directory is most of a read by ranges anyway. */
const RANGED_MIN_SIZE = 1 << 20;
/** The first tail read: the EOCD record with a maximal comment, and most central directories. */
const TAIL = 128 << 10;

/**
 * Bytes `[start, end)` of the file at `path`.
 * @throws InputFileError when the file ends before `end` (it changed since it was mounted)
 */
export async function readFileRange(path: string, start: number, end: number): Promise<Uint8Array> {
  const file = await open(path, 'r');
  try {
    const out = new Uint8Array(end - start);
    let done = 0;
    while (done < out.length) {
      const { bytesRead } = await file.read(out, done, out.length - done, start + done);
      if (bytesRead === 0) {
        throw new InputFileError(
          `ends at byte ${start + done}, before ${end}: the file changed while it was read`,
        );
      }
      done += bytesRead;
    }
    return out;
  } finally {
    await file.close();
  }
}

/**
 * Mounts the pack at `path` over what `vfs` holds, as `label`: a large one by its central
 * directory, its entries read from the file when read; a small one whole. Returns the file's
 * bytes to serve, by ranges.
 *
 * @throws InputFileError for a folder, a device or a FIFO (before reading a byte); PK3Error for a
 *   file that is no archive
 */
export async function mountFilePK3(vfs: VirtualFS, path: string, label = path): Promise<FileBody> {
  const info = await stat(path);
  if (info.size < RANGED_MIN_SIZE || !info.isFile()) {
    // readInputFile says what a folder or device is; a small pack is read at once.
    const bytes = await readInputFile(path);
    vfs.addPK3(bytes, label);
    return { size: bytes.length, read: async (start, end) => bytes.subarray(start, end) };
  }
  const { size } = info;
  const from = Math.max(0, size - TAIL);
  let tail = await readFileRange(path, from, size);
  const start = PK3Archive.directoryStart(tail, size);
  if (start < from) {
    const whole = new Uint8Array(size - start);
    whole.set(await readFileRange(path, start, from), 0);
    whole.set(tail, from - start);
    tail = whole;
  }
  // No lifetime total: the VFS's budget bounds what each load inflates.
  const archive = PK3Archive.openTail(tail, size, { maxTotalInflated: Number.POSITIVE_INFINITY });
  const body = bodyOf(path, size);
  vfs.addPartialPK3(archive, (s, e) => body.read(s, e), label);
  return body;
}
