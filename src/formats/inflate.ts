/**
 * Raw deflate by the platform's own inflater (the Compression Streams API: native zlib in
 * browsers, Node and Deno), where there is one.
 *
 * CONTRIBUTOR NOTES: fflate's inflateSync took ~150 ms of the ~330 ms of loadPlayer for sergei
 * (4 MB of MD3 and TGA) in headless Chromium (bench/content-profile.ts); native zlib does the
 * same in a fraction. A DecompressionStream costs a stream and a few promises per call, more than
 * fflate spends on a small entry: only entries of NATIVE_INFLATE_MIN_BYTES or more use it.
 */

/** Deflated entries smaller than this are inflated by fflate: the stream's overhead is more. */
export const NATIVE_INFLATE_MIN_BYTES = 16 * 1024;

/**
 * The raw deflate stream `data` inflated to at most `limit` bytes (more output is cut there and
 * the stream cancelled, so a bomb costs `limit`), or undefined where the platform has no native
 * inflater or it refused the stream: the caller then decides with its own inflater.
 */
export async function inflateRawNative(
  data: Uint8Array,
  limit: number,
): Promise<Uint8Array | undefined> {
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
