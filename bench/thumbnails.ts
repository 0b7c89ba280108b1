/**
 * Issue 18's thumbnails: the 12 players of the players pack at 256x256, by one
 * `md3-toon render --all` against 12 separate `md3-toon render` calls, in the same run. Each is
 * a plain `node` process of the built command (`npm run build` first), as users run it: without
 * the allocator settings npm run bench gives its own process. The batch's split (browser start,
 * page, each picture) comes from its own `--report`.
 *
 * The batch runs several times, between runs of the separate calls (batch, a share of the
 * separate calls, batch, ...), and its median stands: one batch of 10 s against 70 s of single
 * calls put a passing load spike on one side only (the same build measured 8.3 s and 10 s).
 */
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import type { RenderReport } from '../src/cli/report.js';
import { median } from './stats.js';

const BIN = fileURLToPath(new URL('../bin/md3-toon.js', import.meta.url));
const PK3 =
  process.env.MD3TOON_OPENARENA_PK3 ?? '/usr/share/games/openarena/baseoa/pak2-players.pk3';
const SIZE = ['--width', '256', '--height', '256'];

/** The command once, as a user runs it: its wall time in ms; throws if it failed. */
function command(args: string[]): number {
  const env = { ...process.env };
  for (const k of ['MALLOC_MMAP_THRESHOLD_', 'MALLOC_TRIM_THRESHOLD_', 'MALLOC_TOP_PAD_']) {
    delete env[k];
  }
  const t0 = performance.now();
  const r = spawnSync('node', [BIN, ...args], { env, encoding: 'utf8' });
  const ms = performance.now() - t0;
  if (r.status !== 0) {
    throw new Error(`bench: md3-toon ${args.join(' ')} exited ${r.status}: ${r.stderr.trim()}`);
  }
  return ms;
}

const round = (ms: number) => Math.round(ms);

export interface ThumbnailsBenchOptions {
  /**
   * These players only, given to one `render` as several inputs (a smoke run's quick check);
   * default every player of the pack, by `render --all`.
   */
  players?: string[];
  /** Separate `render` calls for the first this many players only (default: every one). */
  separate?: number;
  /** How many times the batch runs, between the separate calls (default 3): its median stands. */
  batches?: number;
}

export function runThumbnailsBenchmark(options: ThumbnailsBenchOptions = {}) {
  const dir = mkdtempSync(join(tmpdir(), 'md3-toon-thumbnails-'));
  try {
    const inputs = options.players?.map((p) => `${PK3}:models/players/${p}`) ?? [PK3, '--all'];
    const batches = Math.max(1, options.batches ?? 3);
    const runs: { wallMs: number; report: RenderReport; written: number }[] = [];
    const batch = (k: number) => {
      const reportFile = join(dir, `report-${k}.json`);
      const wallMs = command([
        'render',
        ...inputs,
        '--out-dir',
        dir,
        ...SIZE,
        '--report',
        reportFile,
      ]);
      const report = JSON.parse(readFileSync(reportFile, 'utf8')) as RenderReport;
      const players = options.players ?? report.items.map((i) => i.label);
      const written = players.filter((p) => existsSync(join(dir, `${p}.png`))).length;
      for (const p of players) rmSync(join(dir, `${p}.png`), { force: true });
      runs.push({ wallMs, report, written });
    };
    batch(0);
    const players = options.players ?? runs[0].report.items.map((i) => i.label);
    const calls = players.slice(0, options.separate ?? players.length);
    const separate: { player: string; ms: number }[] = [];
    // The separate calls in batches - 1 shares, a batch after each.
    for (let k = 1; k < batches || separate.length < calls.length; k++) {
      const share = Math.ceil((calls.length * k) / Math.max(1, batches - 1));
      for (const player of calls.slice(separate.length, share)) {
        separate.push({
          player,
          ms: round(
            command([
              'render',
              `${PK3}:models/players/${player}`,
              '--out',
              join(dir, `${player}-one.png`),
              ...SIZE,
            ]),
          ),
        });
      }
      if (k < batches) batch(k);
    }
    // The batch of median wall time, and its split.
    const middle = [...runs].sort((a, b) => a.wallMs - b.wallMs)[Math.floor(runs.length / 2)];
    const { report } = middle;
    const batchMs = middle.wallMs;
    const written = Math.min(...runs.map((r) => r.written));
    const items = report.items.map((i) => ({ label: i.label, ms: i.renderMs }));
    // Every player's call, or (a smoke run) the calls made, scaled to every player.
    const separateMs = round(
      (separate.reduce((a, b) => a + b.ms, 0) * players.length) / Math.max(1, separate.length),
    );
    // One more thumbnail: a picture after the first (which loads the content).
    const marginalMs = median(items.slice(1).map((i) => i.ms));
    return {
      players: players.length,
      /** Pictures each batch wrote (the fewest of its runs): one per player. */
      written,
      size: '256x256',
      batch: {
        wallMs: round(batchMs),
        /** Every run's wall time, in order (the median's split is the one below). */
        runsMs: runs.map((r) => round(r.wallMs)),
        browserStartMs: report.timings.browserMs,
        pageMs: report.timings.pageMs,
        firstPictureMs: items[0]?.ms,
        marginalMs: round(marginalMs),
        items,
      },
      separate: {
        wallMs: separateMs,
        medianMs: round(median(separate.map((s) => s.ms))),
        calls: separate,
      },
      speedup: Math.round((separateMs / batchMs) * 10) / 10,
      targets: {
        speedupAtLeast8: separateMs / batchMs >= 8,
        batchUnder15s: batchMs < 15_000,
        marginalUnder600ms: marginalMs < 600,
      },
    };
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}
