import { nodeZlib } from './platform.js';

/**
 * Raw deflate by the platform's own inflater, where there is one: Node's zlib, synchronously,
 * where the runtime hands out its built-in modules (`process.getBuiltinModule`, Node 20.16+, no
 * import: this module stays platform-neutral), else the Compression Streams API (native zlib in
 * browsers, Deno and older Node).
 *
 * CONTRIBUTOR NOTES: fflate's inflateSync took ~150 ms of the ~330 ms of loadPlayer for sergei
 * (4 MB of MD3 and TGA) in headless Chromium (bench/content-profile.ts); native zlib does the
 * same in a fraction. Every deflated entry goes native, the small ones too: a DecompressionStream
 * costs a stream and a few promises per call, more than fflate spends on a 1 KB entry, but a page
 * that inflates its small entries with fflate makes fflate's inflate hot, and V8 then compiles
 * that large function five times over (Maglev, TurboFan, on-stack replacement): ~420 ms of a
 * background thread's CPU in a 12-player `render --all`, of ~1.6 s compiling in all (V8's
 * --trace-opt). With small entries native too, fflate's inflate was never compiled there.
 */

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
  return decompressed('deflate-raw', [data], limit);
}

/**
 * `parts` through a DecompressionStream of `format`: at most `limit` bytes (the stream is
 * cancelled there), or undefined where the stream refused them.
 */
async function decompressed(
  format: CompressionFormat,
  parts: readonly Uint8Array[],
  limit: number,
): Promise<Uint8Array | undefined> {
  try {
    const stream = new DecompressionStream(format);
    const writer = stream.writable.getWriter();
    // None awaited: the reads below drive the stream, and its errors reach them.
    for (const part of parts) writer.write(part as Uint8Array<ArrayBuffer>).catch(() => {});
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

/**
 * True where {@link inflateRawChecked} checks what it inflates: the Compression Streams API
 * without Node's zlib (whose own crc32 checks as fast after {@link inflateRawNative}).
 */
export function checkedInflateAvailable(): boolean {
  return nodeZlib() === undefined && typeof DecompressionStream === 'function';
}

/** The gzip member header with no name, time or extra fields (RFC 1952): method 8, OS unknown. */
const GZIP_HEADER = new Uint8Array([0x1f, 0x8b, 8, 0, 0, 0, 0, 0, 0, 255]);

/**
 * The raw deflate stream `data` inflated inside a gzip member whose trailer says `crc32` and
 * `size`, so that the platform's zlib checks both while it inflates (a zip entry's CRC-32 is
 * gzip's): the bytes when the stream inflates to exactly `size` bytes with that CRC-32, else
 * undefined (no Compression Streams API, a corrupt stream, another size or CRC) for the caller
 * to read the entry its own way and say why. More than `size` bytes stop the stream there.
 *
 * CONTRIBUTOR NOTES: in headless Chromium, 4.8 MB of a player's MD3s and TGAs inflated in 37 ms
 * this way against 43 ms for the same raw inflate followed by the JavaScript crc32.
 */
export async function inflateRawChecked(
  data: Uint8Array,
  size: number,
  crc32: number,
): Promise<Uint8Array | undefined> {
  if (typeof DecompressionStream !== 'function') return undefined;
  const trailer = new Uint8Array(8);
  const view = new DataView(trailer.buffer);
  view.setUint32(0, crc32 >>> 0, true);
  view.setUint32(4, size >>> 0, true);
  // One byte more than the size: a stream that inflates to more shows as filling it.
  const out = await decompressed('gzip', [GZIP_HEADER, data, trailer], size + 1);
  return out?.length === size ? out : undefined;
}
