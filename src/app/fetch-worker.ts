/**
 * The shared worker of {@link sharedFetch} (shared-fetch.ts): GETs for the page, each answer read
 * whole here and handed over as one buffer.
 */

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

const scope = globalThis as unknown as {
  addEventListener(type: 'connect', listener: (event: MessageEvent) => void): void;
};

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
    fetch(job.url, { headers: job.headers, signal: controller.signal })
      .then(async (response) => {
        const body = await response.arrayBuffer();
        const { status, statusText } = response;
        const answer: FetchAnswer = {
          id,
          status,
          statusText,
          headers: [...response.headers],
          body,
        };
        port.postMessage(answer, [body]);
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
