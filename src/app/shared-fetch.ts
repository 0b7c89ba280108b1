/**
 * A `fetch` whose GETs are made by a shared worker (fetch-worker.ts), each answer handed over
 * whole: for the picks a batch of still pictures builds ahead (`PictureRequest.readAside`).
 *
 * Why: the bytes a player's pictures read (2-6 MB of a pack) cost the page's main thread their
 * network reads, and the CLI's automation (Playwright) watches the page's and its dedicated
 * workers' network, with events and a copy of each answer for its inspector. It leaves shared
 * workers alone, and their reads run on their own thread: the CPU of a batch's picture, all
 * processes, went from 396 to 324 ms (the players pack at 256 px, on 2 cores). The same reason
 * makes it opt-in: a page.route() of the page does not see these reads.
 * Where a shared worker cannot start (no SharedWorker, a policy that refuses it), the page's own
 * fetch.
 */
import type { FetchAnswer, FetchJob } from './fetch-worker.js';

/** Statuses whose response has no body (a Response of one with a body is a TypeError). */
const NULL_BODY = new Set([101, 103, 204, 205, 304]);

/**
 * `body` as a stream of one chunk: read without a copy. (A Response made of the ArrayBuffer
 * itself hands it over in a copy: 30-40 ms for the 2.5 MB of a player, on the main thread.)
 */
function whole(body: ArrayBuffer): ReadableStream<Uint8Array> {
  return new ReadableStream({
    start(controller) {
      controller.enqueue(new Uint8Array(body));
      controller.close();
    },
  });
}

/** The worker's port once started; undefined before, or for good once it failed to start. */
let port: MessagePort | undefined;
let refused = false;
/** Requests sent to the worker, by id: how to answer them, and what they asked. */
const waiting = new Map<
  number,
  {
    resolve(response: Response): void;
    reject(error: unknown): void;
    url: string;
    init: RequestInit | undefined;
  }
>();
let lastId = 0;

/** The worker's port, started now if it is not running; undefined where it cannot start. */
function started(): MessagePort | undefined {
  if (refused) return undefined;
  if (port) return port;
  let worker: SharedWorker;
  try {
    worker = new SharedWorker(new URL('./fetch-worker.ts', import.meta.url), { type: 'module' });
  } catch {
    refused = true;
    return undefined;
  }
  const own = worker.port;
  own.addEventListener('message', (event: MessageEvent<FetchAnswer>) => {
    const answer = event.data;
    const job = waiting.get(answer.id);
    waiting.delete(answer.id);
    if (!job) return;
    if ('error' in answer) {
      job.reject(
        answer.aborted
          ? new DOMException('The request was aborted', 'AbortError')
          : new TypeError(`Failed to fetch ${job.url}: ${answer.error}`),
      );
      return;
    }
    const { status, statusText, headers, body } = answer;
    job.resolve(
      new Response(NULL_BODY.has(status) ? null : whole(body), { status, statusText, headers }),
    );
  });
  worker.addEventListener('error', () => {
    // It did not start: what waits on it is asked of the page's own fetch, and all after it.
    refused = true;
    port = undefined;
    for (const job of waiting.values()) fetch(job.url, job.init).then(job.resolve, job.reject);
    waiting.clear();
  });
  own.start();
  port = own;
  return own;
}

/**
 * `fetch(input, init)`: a GET with headers and a signal by the shared worker, its answer read
 * whole there; anything else (another method, a body, credentials, a Request) by the page.
 */
export const sharedFetch = ((input: RequestInfo | URL, init?: RequestInit): Promise<Response> => {
  const plain =
    !(input instanceof Request) &&
    (init?.method ?? 'GET').toUpperCase() === 'GET' &&
    init?.body == null &&
    init?.credentials === undefined;
  const target = plain ? started() : undefined;
  if (!target) return fetch(input, init);
  // Resolved here: the worker's base URL is its script's, not the page's.
  const url = new URL(String(input), document.baseURI).href;
  const signal = init?.signal ?? undefined;
  if (signal?.aborted) return Promise.reject(signal.reason);
  const id = ++lastId;
  return new Promise<Response>((resolve, reject) => {
    const aborted = () => {
      if (!waiting.delete(id)) return;
      target.postMessage({ id, abort: true } satisfies FetchJob);
      reject(signal?.reason);
    };
    // Answered or failed: the signal lets go of it.
    const done = () => signal?.removeEventListener('abort', aborted);
    waiting.set(id, {
      resolve: (response) => {
        done();
        resolve(response);
      },
      reject: (error) => {
        done();
        reject(error);
      },
      url,
      init,
    });
    signal?.addEventListener('abort', aborted, { once: true });
    target.postMessage({ id, url, headers: [...new Headers(init?.headers)] } satisfies FetchJob);
  });
}) as typeof fetch;
