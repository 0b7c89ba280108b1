/**
 * A `.pk3` URL read by HTTP ranges, over a real loopback server that honours `Range` (and one
 * that ignores it): a player of the 77 MB OpenArena pack costs its own files, not the pack; it
 * loads as the pack read whole loads it; progress still ends at 1; a server without ranges is
 * read whole; a range answered wrongly is a clear error.
 */
import { createServer, type Server } from 'node:http';
import type { AddressInfo } from 'node:net';
import { zipSync } from 'fflate';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { VirtualFS } from '../../src/formats/vfs.js';
import { ContentCache } from '../../src/three/content.js';
import { loadPlayer } from '../../src/three/player.js';
import { RemoteError } from '../../src/view/http.js';
import { RANGED_MIN_SIZE } from '../../src/view/ranged-pk3.js';
import { loadFromURL } from '../../src/view/remote.js';
import { readOpenArenaPk3 } from '../utils/openarena.js';

const PK3 = readOpenArenaPk3();
/** A pack over the ranged size that is quick to read whole: sergei's folder and some noise. */
const SMALL = (() => {
  const whole = new VirtualFS();
  whole.addPK3(PK3, 'pak2-players.pk3');
  const noise = new Uint8Array(RANGED_MIN_SIZE);
  for (let i = 0, x = 1; i < noise.length; i++) {
    x = (Math.imul(x, 1664525) + 1013904223) >>> 0;
    noise[i] = x >>> 24;
  }
  return { whole, noise };
})();
let small: Uint8Array;
let server: Server;
let base: string;
/** Bytes of bodies written, and the requests, since the last reset. */
let sent = 0;
let requests: string[] = [];

beforeAll(async () => {
  const files: Record<string, Uint8Array> = { 'noise.bin': SMALL.noise };
  for (const path of SMALL.whole.list('models/players/sergei/')) {
    files[path] = await SMALL.whole.read(path);
  }
  small = zipSync(files);
  server = createServer((req, res) => {
    const path = req.url ?? '';
    requests.push(`${req.method} ${path} ${req.headers.range ?? ''}`.trim());
    const range = /^bytes=(\d+)-(\d+)$/.exec(req.headers.range ?? '');
    const write = (status: number, body: Uint8Array, headers: Record<string, string> = {}) => {
      res.writeHead(status, { 'content-length': String(body.length), ...headers });
      // In chunks, so a client that drops the body stops the transfer early.
      let at = 0;
      const pump = (): void => {
        while (at < body.length) {
          const chunk = body.subarray(at, at + 65_536);
          at += chunk.length;
          sent += chunk.length;
          if (!res.write(chunk)) {
            res.once('drain', pump);
            return;
          }
        }
        res.end();
      };
      res.on('close', () => {
        at = body.length;
      });
      pump();
    };
    if (path === '/ranges/pak2-players.pk3' && range) {
      const start = Number(range[1]);
      const end = Number(range[2]) + 1;
      write(206, PK3.subarray(start, end), {
        'content-range': `bytes ${start}-${end - 1}/${PK3.length}`,
      });
    } else if (path === '/short/pak2-players.pk3' && range) {
      write(206, PK3.subarray(Number(range[1]), Number(range[2])));
    } else if (path === '/plain/small.pk3' || path === '/ranges/small.pk3') {
      if (range && path.startsWith('/ranges/')) {
        const start = Number(range[1]);
        const end = Math.min(Number(range[2]) + 1, small.length);
        write(206, small.subarray(start, end), {
          'content-range': `bytes ${start}-${end - 1}/${small.length}`,
        });
      } else {
        write(200, small);
      }
    } else if (/^\/(ranges|short)\/pak2-players\.pk3$/.test(path)) {
      write(200, PK3);
    } else {
      res.writeHead(404).end();
    }
  });
  await new Promise<void>((resolve) => server.listen(0, '127.0.0.1', resolve));
  base = `http://127.0.0.1:${(server.address() as AddressInfo).port}/`;
});

afterAll(async () => {
  await new Promise((resolve) => server.close(resolve));
});

function reset(): void {
  sent = 0;
  requests = [];
}

describe('a .pk3 URL by ranges', () => {
  it('reads a player of the pack for a few percent of its bytes, as the whole pack loads it', async () => {
    expect(PK3.length).toBeGreaterThan(RANGED_MIN_SIZE);
    reset();
    const progress: number[] = [];
    const { source } = await loadFromURL(`${base}ranges/pak2-players.pk3#sergei`, {
      onProgress: (f) => progress.push(f),
    });
    expect(source.player).toBe('sergei');
    const player = await loadPlayer(source.content, 'sergei');
    const ranged = sent;
    console.log(
      `sergei from a ${PK3.length}-byte pack by ranges: ${ranged} bytes sent in ${requests.length} requests`,
    );
    expect(ranged).toBeLessThan(PK3.length * 0.05);
    expect(requests[0]).toBe('GET /ranges/pak2-players.pk3 bytes=0-65535');
    expect(requests.every((r) => /^GET \S+ bytes=\d+-\d+$/.test(r))).toBe(true);
    // Four rounds: the head, the tail, the models, skins and scripts, then their images.
    expect(requests.length).toBeLessThanOrEqual(16);
    expect(progress.at(-1)).toBe(1);
    for (let i = 1; i < progress.length; i++) {
      expect(progress[i]).toBeGreaterThan(progress[i - 1]);
    }

    const whole = new VirtualFS();
    whole.addPK3(PK3, 'pak2-players.pk3');
    const reference = await loadPlayer(new ContentCache(whole), 'sergei');
    const shape = (p: typeof player) =>
      (['lower', 'upper', 'head'] as const).map((part) =>
        p.parts[part].models[0].surfaces.map((s) => [s.name, s.surface.numVerts]),
      );
    expect(shape(player)).toEqual(shape(reference));
    const codes = (p: typeof player) => p.diagnostics.map((d) => `${d.code} ${d.where}`).sort();
    expect(codes(player)).toEqual(codes(reference));
    expect(source.content.vfs.list()).toEqual(whole.list());
    player.dispose();
    reference.dispose();
  });

  it('reads the pack whole from a server that ignores ranges, or when told to', async () => {
    reset();
    expect(small.length).toBeGreaterThan(RANGED_MIN_SIZE);
    const { source } = await loadFromURL(`${base}plain/small.pk3#sergei`);
    expect(source.player).toBe('sergei');
    // The range request for the head is answered with the whole file, which is read as it is.
    expect(requests).toEqual(['GET /plain/small.pk3 bytes=0-65535']);
    expect(sent).toBe(small.length);
    reset();
    await loadFromURL(`${base}ranges/small.pk3#sergei`, { ranges: false });
    expect(requests).toEqual(['GET /ranges/small.pk3']);
    // The same server, with ranges: the noise is never read.
    reset();
    await loadFromURL(`${base}ranges/small.pk3#sergei`);
    expect(requests.length).toBeGreaterThan(2);
    expect(sent).toBeLessThan(small.length - SMALL.noise.length / 2);
  });

  it('says so when a server answers a range with other bytes', async () => {
    const error: unknown = await loadFromURL(`${base}short/pak2-players.pk3`).catch((e) => e);
    expect(error).toBeInstanceOf(RemoteError);
    expect((error as RemoteError).code).toBe('HTTP');
    expect((error as RemoteError).message).toMatch(
      /short\/pak2-players\.pk3: asked for bytes \d+-\d+, the server answered \d+ bytes/,
    );
  });
});
