/**
 * The files a loader reads besides its own (a model's textures and skin), fetched the way
 * three.js's loaders fetch theirs: each URL through the manager's URL modifier, announced with
 * `itemStart`/`itemEnd`, with the loader's request headers and credentials. A file that is not
 * there (404, 410, or an HTML page in its place) is not an error to the manager: the engine's extension fallback looks for
 * `x.jpg` after `x.tga`, and a miss is how it learns which one exists.
 */
import type { Loader } from 'three';
import { messageOf } from '../formats/error.js';

/** A resource that could not be read (other than a file that is not there). */
export class ResourceError extends Error {
  override readonly name = 'ResourceError';
  readonly url: string;
  readonly status: number | undefined;

  constructor(url: string, message: string, status?: number, cause?: unknown) {
    super(`${url}: ${message}`, cause === undefined ? undefined : { cause });
    this.url = url;
    this.status = status;
  }
}

/**
 * The bytes at `url` (resolved by the loader's manager), or undefined when the server says the
 * file is not there.
 * @throws ResourceError for another error status or a failed request; the signal's reason when
 *   aborted
 */
export async function fetchResource(
  loader: Loader,
  url: string,
  signal?: AbortSignal,
): Promise<Uint8Array | undefined> {
  const manager = loader.manager;
  const resolved = manager.resolveURL(url);
  manager.itemStart(resolved);
  try {
    let response: Response;
    try {
      response = await fetch(resolved, {
        headers: new Headers(loader.requestHeader),
        credentials: loader.withCredentials ? 'include' : 'same-origin',
        ...(signal ? { signal } : {}),
      });
    } catch (error) {
      if (signal?.aborted) throw signal.reason;
      throw new ResourceError(resolved, `request failed (${messageOf(error)})`, undefined, error);
    }
    // A server that answers every unknown path with its index.html means "not there" too.
    const html = /^text\/html/i.test(response.headers.get('content-type') ?? '');
    if (response.status === 404 || response.status === 410 || (response.ok && html)) {
      await response.body?.cancel();
      return undefined;
    }
    if (!response.ok) {
      await response.body?.cancel();
      throw new ResourceError(resolved, `HTTP ${response.status}`, response.status);
    }
    return new Uint8Array(await response.arrayBuffer());
  } catch (error) {
    manager.itemError(resolved);
    throw error;
  } finally {
    manager.itemEnd(resolved);
  }
}
