import { readdirSync, readFileSync } from 'node:fs';
import { zipSync } from 'fflate';
import { afterEach, describe, expect, it, vi } from 'vitest';
import { ContentPool } from '../../src/element/content-pool.js';

const DIR = 'public/models/players/toonbot/';
const PK3 = zipSync(
  Object.fromEntries(
    readdirSync(DIR).map((f) => [
      `models/players/toonbot/${f}`,
      new Uint8Array(readFileSync(DIR + f)),
    ]),
  ),
);

/** A fetch that serves the pk3 at /p.pk3 and counts requests; `hold` delays the answer. */
function serve(hold?: Promise<void>) {
  const requests: { url: string; signal: AbortSignal | undefined }[] = [];
  const fake = async (input: RequestInfo | URL, init?: RequestInit) => {
    requests.push({ url: String(input), signal: init?.signal ?? undefined });
    await hold;
    if (init?.signal?.aborted) throw init.signal.reason;
    if (new URL(String(input)).pathname !== '/p.pk3') return new Response('no', { status: 404 });
    return new Response(PK3 as Uint8Array<ArrayBuffer>, {
      headers: { 'content-length': String(PK3.length) },
    });
  };
  vi.stubGlobal('fetch', fake);
  return requests;
}

afterEach(() => {
  vi.unstubAllGlobals();
});

describe('ContentPool', () => {
  it('fetches a file once for every element that names it, and frees it after the last', async () => {
    const requests = serve();
    const pool = new ContentPool();
    const a = pool.acquire('http://x.test/p.pk3#models/players/toonbot/', { skin: 'default' });
    const b = pool.acquire('http://x.test/p.pk3#toonbot', { skin: 'default' });
    const [ca, cb] = await Promise.all([a.content, b.content]);
    expect(requests).toHaveLength(1);
    expect(ca.source.content).toBe(cb.source.content);
    expect(ca.source.label).toBe('http://x.test/p.pk3#models/players/toonbot/');
    expect(cb.source.player).toBe('toonbot');
    const dispose = vi.spyOn(ca.source.content, 'dispose');
    a.release();
    a.release();
    expect(dispose).not.toHaveBeenCalled();
    expect(pool.size).toBe(1);
    b.release();
    await Promise.resolve();
    await Promise.resolve();
    expect(dispose).toHaveBeenCalledTimes(1);
    expect(pool.size).toBe(0);
  });

  it('tells a late joiner the progress so far, and retries after a failure', async () => {
    serve();
    const pool = new ContentPool();
    const first = pool.acquire('http://x.test/p.pk3', { skin: 'default' });
    await first.content;
    const heard: number[] = [];
    const late = pool.acquire('http://x.test/p.pk3', {
      skin: 'default',
      onProgress: (f) => heard.push(f),
    });
    expect(heard).toEqual([1]);
    await late.content;
    first.release();
    late.release();

    const requests = serve();
    const bad = pool.acquire('http://x.test/missing.pk3', { skin: 'default' });
    await expect(bad.content).rejects.toThrow(/HTTP 404/);
    bad.release();
    const again = pool.acquire('http://x.test/missing.pk3', { skin: 'default' });
    await expect(again.content).rejects.toThrow(/HTTP 404/);
    again.release();
    expect(requests).toHaveLength(2);
  });

  it('stops the download when every element lets go before it is done', async () => {
    let go = () => {};
    const requests = serve(
      new Promise<void>((resolve) => {
        go = resolve;
      }),
    );
    const pool = new ContentPool();
    const a = pool.acquire('http://x.test/p.pk3', { skin: 'default' });
    const b = pool.acquire('http://x.test/p.pk3#toonbot', { skin: 'default' });
    a.release();
    expect(requests[0].signal?.aborted).toBe(false);
    b.release();
    expect(requests[0].signal?.aborted).toBe(true);
    go();
    await expect(a.content).rejects.toThrow();
    expect(pool.size).toBe(0);
  });

  it('keys a folder by its skin too', async () => {
    const requests = serve();
    const pool = new ContentPool();
    const a = pool.acquire('http://x.test/models/players/toonbot/', { skin: 'default' });
    const b = pool.acquire('http://x.test/models/players/toonbot/', { skin: 'green' });
    expect(pool.size).toBe(2);
    await Promise.allSettled([a.content, b.content]);
    expect(requests.filter((r) => r.url.endsWith('lower.md3'))).toHaveLength(2);
    a.release();
    b.release();
  });
});
