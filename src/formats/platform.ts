/**
 * What the runtime does natively that the format code would otherwise do in JavaScript: Node's
 * zlib (inflate, CRC-32), found without importing it, so that this code stays platform-neutral.
 *
 * CONTRIBUTOR NOTES: `process.getBuiltinModule` (Node 20.16+, 22.3+) hands out a built-in
 * module synchronously; browsers and older Node have none and take the portable path. Node's
 * DecompressionStream is JavaScript streams over the same zlib: a 1 MB entry took it 2-3 times
 * as long as one synchronous call. zlib's crc32 ran at 2.3 GB/s here against 0.4 GB/s for the
 * slicing-by-8 loop. `md3-toon render --all` reads the players pack's 60 models and 150 images
 * before its first picture.
 */

/** What this code uses of `node:zlib` (crc32: Node 20.15+, 22.2+). */
export interface NodeZlib {
  inflateRawSync(
    data: Uint8Array,
    options: { maxOutputLength: number; chunkSize: number },
  ): Uint8Array;
  crc32?(data: Uint8Array, value?: number): number;
}

/** Node's zlib where the runtime hands out its built-in modules, else undefined. */
export function nodeZlib(): NodeZlib | undefined {
  const runtime = (globalThis as { process?: { getBuiltinModule?(id: string): unknown } }).process;
  let found: unknown;
  try {
    found = runtime?.getBuiltinModule?.('node:zlib');
  } catch {
    return undefined;
  }
  const zlib = found as Partial<NodeZlib> | undefined;
  return typeof zlib?.inflateRawSync === 'function' ? (zlib as NodeZlib) : undefined;
}
