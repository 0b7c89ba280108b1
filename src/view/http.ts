/**
 * HTTP for the view's loaders: one URL fetched whole with byte progress, summed over several
 * requests, and the one error for a URL that could not be read or holds nothing to show.
 */
import type { ContentBudget } from '../formats/budget.js';
import {
  MD3ToonError,
  type MD3ToonErrorCategory,
  type MD3ToonErrorOptions,
  messageOf,
} from '../formats/error.js';

/** Stable codes of {@link RemoteError}. */
export type RemoteErrorCode =
  /** The server answered with an error status, or the request failed (network, CORS). */
  | 'HTTP'
  /** The URL is none of the kinds this reads (.md3, .pk3, folder ending in `/`). */
  | 'BAD_URL'
  /** The archive or folder has no such model or player, or none at all. */
  | 'NOT_FOUND';

/** What a {@link RemoteError} is made with: `file` is the URL. */
export interface RemoteErrorOptions extends MD3ToonErrorOptions {
  readonly file: string;
  /** The HTTP status, for `HTTP` errors that got an answer. */
  readonly status?: number | undefined;
  /** Default: status 404 or 410. */
  readonly missing?: boolean | undefined;
}

/** A URL that could not be read, or whose content holds nothing to show. */
export class RemoteError extends MD3ToonError<RemoteErrorCode> {
  /** Each code's category. */
  static readonly categories: Readonly<Record<RemoteErrorCode, MD3ToonErrorCategory>> =
    Object.freeze({ HTTP: 'io', BAD_URL: 'input', NOT_FOUND: 'not-found' });

  override readonly name = 'RemoteError';
  declare readonly file: string;
  /** The HTTP status, for `HTTP` errors that got an answer. */
  readonly status: number | undefined;
  /**
   * The file is not there: 404 or 410, or an HTML page where a file was asked for (what a
   * server that falls back to its index.html answers for a missing file).
   */
  readonly missing: boolean;

  constructor(code: RemoteErrorCode, message: string, options: RemoteErrorOptions) {
    super(code, RemoteError.categories[code], `${options.file}: ${message}`, message, options);
    this.status = options.status;
    this.missing = options.missing ?? (this.status === 404 || this.status === 410);
  }

  /** The URL (or `src`) that could not be read: the same as `file`. */
  get url(): string {
    return this.file;
  }
}

/** Bytes read so far over every request of a load, and the bytes expected of them so far. */
export interface ByteProgress {
  readonly loaded: number;
  readonly total: number;
}

/** Sums byte counts over several requests into one never-decreasing fraction. */
export class Progress {
  readonly #files = new Map<string, { done: number; total: number }>();
  readonly #report: ((fraction: number, bytes: ByteProgress) => void) | undefined;
  #last = 0;

  constructor(report: ((fraction: number, bytes: ByteProgress) => void) | undefined) {
    this.#report = report;
  }

  track(url: string): (done: number, total: number) => void {
    return (done, total) => {
      this.#files.set(url, { done, total: Math.max(done, total) });
      const { loaded, total: t } = this.#bytes();
      // Short of 1 until everything is read: more requests may follow.
      const fraction = Math.min(0.99, t > 0 ? loaded / t : 0);
      if (fraction > this.#last) {
        this.#last = fraction;
        this.#report?.(fraction, { loaded, total: t });
      }
    };
  }

  finish(): void {
    this.#last = 1;
    const { loaded } = this.#bytes();
    this.#report?.(1, { loaded, total: loaded });
  }

  #bytes(): ByteProgress {
    let loaded = 0;
    let total = 0;
    for (const f of this.#files.values()) {
      loaded += f.done;
      total += f.total;
    }
    return { loaded, total };
  }
}

/**
 * Fetches `url` whole, reporting `(bytesRead, bytesExpected)` as it arrives (expected from
 * Content-Length; 0 when the server does not say).
 * With a `budget`, every byte read counts against its `download` total: a Content-Length over
 * what is left stops before the body, and a body that passes it stops there.
 * @throws RemoteError `HTTP` for an error status or a failed request; BudgetError past the
 *   budget; the signal's reason when aborted
 */
export async function fetchBytes(url: string, options: FetchOptions = {}): Promise<Uint8Array> {
  const response = await request(url, options);
  return readBody(url, response, options.onBytes, options.budget);
}

/** What {@link fetchBytes} and {@link fetchRange} are given. */
export interface FetchOptions {
  signal?: AbortSignal;
  onBytes?: (done: number, total: number) => void;
  fetch?: typeof fetch;
  budget?: ContentBudget;
}

/**
 * The bytes `[start, end)` of `url` by an HTTP range request (`Range: bytes=start-(end-1)`, the
 * form browsers send cross-origin without a preflight). `partial` is true when the server
 * answered with that range (206); a server that ignores ranges answers 200 with the whole body,
 * which is returned as it is (`partial` false). `total` is the file's size: from Content-Range
 * (undefined where a cross-origin server does not expose it), or the whole body's length.
 * Counted against `budget` as {@link fetchBytes}.
 * @throws RemoteError `HTTP` for an error status, a failed request, or a 206 answer whose length
 *   is not the range's (short only where the file ends)
 */
export async function fetchRange(
  url: string,
  start: number,
  end: number,
  options: FetchOptions = {},
): Promise<{ bytes: Uint8Array; partial: boolean; total: number | undefined }> {
  const response = await request(url, options, { range: `bytes=${start}-${end - 1}` });
  const partial = response.status === 206;
  // "bytes 0-99/1234": readable same-origin, or cross-origin where the server exposes it.
  const total = /\/(\d+)\s*$/.exec(response.headers.get('content-range') ?? '')?.[1];
  const size = total === undefined ? undefined : Number(total);
  const bytes = await readBody(url, response, options.onBytes, options.budget);
  const expected = Math.min(end, size ?? end) - start;
  if (partial && bytes.length !== expected) {
    throw new RemoteError(
      'HTTP',
      `asked for bytes ${start}-${end - 1}, the server answered ${bytes.length} bytes`,
      { file: url, status: 206 },
    );
  }
  return { bytes, partial, total: partial ? size : bytes.length };
}

/**
 * The length of `url`'s body by a HEAD request, when the server gives it uncompressed; undefined
 * when it does not say or the request fails (a server without HEAD).
 * @throws the signal's reason when aborted
 */
export async function contentLength(
  url: string,
  options: { signal?: AbortSignal; fetch?: typeof fetch } = {},
): Promise<number | undefined> {
  let response: Response;
  try {
    response = await (options.fetch ?? fetch)(url, {
      method: 'HEAD',
      ...(options.signal ? { signal: options.signal } : {}),
    });
  } catch {
    if (options.signal?.aborted) throw options.signal.reason;
    return undefined;
  }
  await response.body?.cancel();
  const encoding = response.headers.get('content-encoding') ?? 'identity';
  const length = Number(response.headers.get('content-length') ?? Number.NaN);
  return response.ok && encoding === 'identity' && Number.isSafeInteger(length)
    ? length
    : undefined;
}

async function request(
  url: string,
  options: { signal?: AbortSignal; fetch?: typeof fetch },
  headers?: Record<string, string>,
): Promise<Response> {
  let response: Response;
  try {
    response = await (options.fetch ?? fetch)(url, {
      ...(options.signal ? { signal: options.signal } : {}),
      ...(headers ? { headers } : {}),
    });
  } catch (error) {
    if (options.signal?.aborted) throw options.signal.reason;
    throw new RemoteError('HTTP', `request failed (${messageOf(error)})`, {
      file: url,
      cause: error,
    });
  }
  if (!response.ok) {
    throw new RemoteError('HTTP', `HTTP ${response.status}`, {
      file: url,
      status: response.status,
    });
  }
  const type = response.headers.get('content-type') ?? '';
  if (
    /^text\/html/i.test(type) &&
    !/\.html?$/i.test(new URL(response.url || url, 'http://x/').pathname)
  ) {
    await response.body?.cancel();
    throw new RemoteError(
      'HTTP',
      'the server answered with an HTML page, not the file (is the path right?)',
      { file: url, status: response.status, missing: true },
    );
  }
  return response;
}

async function readBody(
  url: string,
  response: Response,
  onBytes: ((done: number, total: number) => void) | undefined,
  budget: ContentBudget | undefined,
): Promise<Uint8Array> {
  const length = Number(response.headers.get('content-length') ?? 0);
  // Compressed answers give the compressed length: not a total to count decoded bytes against.
  const encoded = (response.headers.get('content-encoding') ?? 'identity') !== 'identity';
  const total = Number.isFinite(length) && !encoded ? length : 0;
  if (budget && total > budget.left('download')) {
    // Over the budget by its Content-Length: not a byte of the body is read.
    await response.body?.cancel();
    budget.charge('download', total, url);
  }
  const reader = response.body?.getReader();
  if (!reader) {
    const bytes = new Uint8Array(await response.arrayBuffer());
    budget?.charge('download', bytes.length, url);
    onBytes?.(bytes.length, bytes.length);
    return bytes;
  }
  const chunks: Uint8Array[] = [];
  let done = 0;
  onBytes?.(0, total);
  let overBudget = false;
  try {
    for (;;) {
      const next = await reader.read();
      if (next.done) break;
      if (budget && next.value.length > budget.left('download')) {
        // Past the budget: the download stops here, and the charge below says why.
        overBudget = true;
        await reader.cancel();
      }
      budget?.charge('download', next.value.length, url);
      chunks.push(next.value);
      done += next.value.length;
      onBytes?.(done, total);
    }
  } catch (error) {
    if (overBudget) throw error;
    throw new RemoteError('HTTP', `reading failed (${messageOf(error)})`, {
      file: url,
      cause: error,
    });
  }
  if (chunks.length === 1) return chunks[0];
  const bytes = new Uint8Array(done);
  let at = 0;
  for (const c of chunks) {
    bytes.set(c, at);
    at += c.length;
  }
  onBytes?.(done, done);
  return bytes;
}
