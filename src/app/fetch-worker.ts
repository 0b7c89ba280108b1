/**
 * The shared worker of {@link sharedFetch} (shared-fetch.ts): GETs for the page, each answer read
 * whole here and handed over as one buffer.
 *
 * Where the page's server speaks it (the CLI's, render-page.ts), a GET of its own origin goes
 * over one WebSocket ({@link ASIDE_PATH}) instead of a request of its own: Chromium's loopback
 * fetch cost 24 ms of CPU per MB here and about 1.8 ms a request, its WebSocket 8 ms per MB.
 * Anything else, or every GET once the socket did not open or closed, is this worker's fetch.
 */
import { ASIDE_PATH, type AsideAsk, type AsideHead } from '../view/page-hooks.js';

/** What the page asks for: a GET of `url` with `headers`, or the abort of request `id`. */
export type FetchJob =
  { id: number; url: string; headers: [string, string][] } | { id: number; abort: true };

/** The answer: the response's status, headers and body (transferred), or why it failed. */
export type FetchAnswer =
  | {
      id: number;
      status: number;
      statusText: string;
      headers: [string, string][];
      body: ArrayBuffer;
    }
  | { id: number; error: string; aborted: boolean };

/**
 * How long the socket may take to open before its GETs are fetched instead: the CLI's server
 * opens it in a few ms; a server that takes the upgrade and never answers holds nothing up.
 */
export const ASIDE_OPEN_MS = 2000;

/** An answer as the page is given it, without its id. */
type Answered = Omit<Extract<FetchAnswer, { body: ArrayBuffer }>, 'id'>;

/**
 * GETs over one WebSocket to the page's server. `get` resolves undefined where the socket is
 * not there for it (it did not open, or closed before the answer came): the caller fetches.
 */
class Aside {
  readonly #socket: WebSocket;
  /** True once open; false for good once it failed or closed. */
  #state: Promise<boolean>;
  #last = 0;
  readonly #waiting = new Map<number, (answer: Answered | undefined) => void>();
  /** A head whose body is the next binary message. */
  #head: AsideHead | undefined;

  constructor(url: string) {
    const socket = new WebSocket(url);
    socket.binaryType = 'arraybuffer';
    this.#socket = socket;
    let late: ReturnType<typeof setTimeout> | undefined;
    this.#state = new Promise<boolean>((resolve) => {
      // Given up on: its GETs are fetched, and it is closed if it opens later (Chromium's
      // close() of a socket still connecting waits on the server).
      late = setTimeout(() => resolve(false), ASIDE_OPEN_MS);
      socket.addEventListener('open', () => resolve(true), { once: true });
      socket.addEventListener('close', () => resolve(false), { once: true });
    });
    void this.#state.then((open) => {
      clearTimeout(late);
      if (!open) socket.close();
    });
    socket.addEventListener('close', () => {
      this.#state = Promise.resolve(false);
      for (const done of this.#waiting.values()) done(undefined);
      this.#waiting.clear();
    });
    socket.addEventListener('message', (event: MessageEvent<string | ArrayBuffer>) => {
      const { data } = event;
      if (typeof data !== 'string') {
        const head = this.#head;
        this.#head = undefined;
        if (head) this.#answer(head, data);
        return;
      }
      let head: AsideHead;
      try {
        head = JSON.parse(data) as AsideHead;
      } catch {
        // Not this server's protocol: what waits on it is fetched.
        socket.close();
        return;
      }
      if (head.body) this.#head = head;
      else this.#answer(head, new ArrayBuffer(0));
    });
  }

  #answer(head: AsideHead, body: ArrayBuffer): void {
    const done = this.#waiting.get(head.id);
    this.#waiting.delete(head.id);
    done?.({ status: head.status, statusText: '', headers: head.headers, body });
  }

  /** The answer to a GET of `path` (this origin's) with `range`; undefined: fetch it instead. */
  async get(
    path: string,
    range: string | undefined,
    signal: AbortSignal,
  ): Promise<Answered | undefined> {
    if (!(await this.#state)) return undefined;
    const id = ++this.#last;
    return new Promise<Answered | undefined>((resolve, reject) => {
      const aborted = () => {
        // Its answer, when it comes, is dropped.
        this.#waiting.delete(id);
        reject(signal.reason);
      };
      if (signal.aborted) {
        aborted();
        return;
      }
      signal.addEventListener('abort', aborted, { once: true });
      this.#waiting.set(id, (answer) => {
        signal.removeEventListener('abort', aborted);
        resolve(answer);
      });
      const ask: AsideAsk = { id, path, ...(range !== undefined ? { range } : {}) };
      this.#socket.send(JSON.stringify(ask));
    });
  }
}

const scope = globalThis as unknown as {
  addEventListener(type: 'connect', listener: (event: MessageEvent) => void): void;
  location: Location;
};

/** The socket, opened by the first GET it could take. */
let aside: Aside | undefined;

/** A GET's answer: over the socket where it can go (this origin, no header but Range), else fetched. */
async function get(
  job: Extract<FetchJob, { url: string }>,
  signal: AbortSignal,
): Promise<Answered> {
  const url = new URL(job.url);
  const range = job.headers.find(([name]) => name.toLowerCase() === 'range')?.[1];
  const plain = job.headers.every(([name]) => name.toLowerCase() === 'range');
  if (url.origin === scope.location.origin && plain) {
    aside ??= new Aside(`${url.protocol === 'https:' ? 'wss' : 'ws'}://${url.host}${ASIDE_PATH}`);
    const answer = await aside.get(url.pathname + url.search, range, signal);
    if (answer) return answer;
  }
  const response = await fetch(job.url, { headers: job.headers, signal });
  const body = await response.arrayBuffer();
  const { status, statusText } = response;
  return { status, statusText, headers: [...response.headers], body };
}

scope.addEventListener('connect', (event) => {
  const [port] = event.ports;
  if (!port) return;
  /** The requests in flight, by id: aborted when the page asks. */
  const running = new Map<number, AbortController>();
  port.addEventListener('message', (message: MessageEvent<FetchJob>) => {
    const job = message.data;
    if ('abort' in job) {
      running.get(job.id)?.abort();
      return;
    }
    const controller = new AbortController();
    running.set(job.id, controller);
    const { id } = job;
    get(job, controller.signal)
      .then((answered) => {
        const answer: FetchAnswer = { id, ...answered };
        port.postMessage(answer, [answered.body]);
      })
      .catch((error: unknown) => {
        const answer: FetchAnswer = {
          id,
          error: error instanceof Error ? error.message : String(error),
          aborted: controller.signal.aborted,
        };
        port.postMessage(answer);
      })
      .finally(() => running.delete(id));
  });
  port.start();
});
