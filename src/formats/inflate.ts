import { nodeZlib } from './platform.js';

/**
 * Raw deflate by the platform's own inflater, where there is one: Node's zlib, synchronously,
 * where the runtime hands out its built-in modules (`process.getBuiltinModule`, Node 20.16+, no
 * import: this module stays platform-neutral), else the Compression Streams API (native zlib in
 * browsers, Deno and older Node).
 *
 * CONTRIBUTOR NOTES: fflate's inflateSync took ~150 ms of the ~330 ms of loadPlayer for sergei
 * (4 MB of MD3 and TGA) in headless Chromium (bench/content-profile.ts); native zlib does the
 * same in a fraction. A DecompressionStream costs a stream and a few promises per call, more than
 * fflate spends on a small entry: only entries of NATIVE_INFLATE_MIN_BYTES or more use it.
 */

/** Deflated entries smaller than this are inflated by fflate: the stream's overhead is more. */
export const NATIVE_INFLATE_MIN_BYTES = 16 * 1024;

/**
 * True for a deflated entry of `compressedSize` bytes the platform's inflater is worth calling
 * for: any size with Node's zlib (one synchronous call), else {@link NATIVE_INFLATE_MIN_BYTES}.
 */
export function nativeInflateFor(compressedSize: number): boolean {
  return compressedSize >= NATIVE_INFLATE_MIN_BYTES || nodeZlib() !== undefined;
}

/**
 * The raw deflate stream `data` inflated to at most `limit` bytes (more output is cut there and
 * the stream cancelled, so a bomb costs `limit`), or undefined where the platform has no native
 * inflater or it refused the stream: the caller then decides with its own inflater.
 */
export async function inflateRawNative(
  data: Uint8Array,
  limit: number,
): Promise<Uint8Array | undefined> {
  const node = nodeZlib();
  if (node) {
    let out: Uint8Array | undefined;
    try {
      // One output chunk of the size expected: no chunks joined (a copy of it all) after.
      out = node.inflateRawSync(data, { maxOutputLength: limit, chunkSize: Math.max(64, limit) });
    } catch (error) {
      // Past `limit` zlib throws instead of cutting: the stream below cuts it there.
      if ((error as { code?: unknown }).code !== 'ERR_BUFFER_TOO_LARGE') return undefined;
    }
    // A plain Uint8Array over the output, not Node's Buffer (whose slice() shares memory).
    if (out) return new Uint8Array(out.buffer, out.byteOffset, out.length);
  }
  if (typeof DecompressionStream !== 'function') return undefined;
  try {
    const stream = new DecompressionStream('deflate-raw');
    const writer = stream.writable.getWriter();
    // Neither awaited: the reads below drive the stream, and its errors reach them.
    writer.write(data as Uint8Array<ArrayBuffer>).catch(() => {});
    writer.close().catch(() => {});
    const reader = stream.readable.getReader();
    const out = new Uint8Array(limit);
    let n = 0;
    for (;;) {
      const { done, value } = await reader.read();
      if (done) break;
      const take = Math.min(value.length, limit - n);
      out.set(take === value.length ? value : value.subarray(0, take), n);
      n += take;
      if (n === limit) {
        await reader.cancel();
        break;
      }
    }
    return n === limit ? out : out.subarray(0, n);
  } catch {
    return undefined;
  }
}
