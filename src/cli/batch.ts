/**
 * Many pictures in one browser: the items of a `md3-toon render` call, taken one after another
 * on one {@link PageSession}. A content's items after its first are shown in place by the page's
 * `showPick` hook (the content mounted once, its shaders compiled once); an item that fails is
 * said in one line and the rest go on.
 */
import { mkdir, writeFile } from 'node:fs/promises';
import { dirname } from 'node:path';
import { messageOf } from '../formats/error.js';
import type { PageDiagnostic, PickRequest, PickShown, PictureRequest } from '../view/page-hooks.js';
import { type CLIIO, PROGRAM, printable } from './common.js';
import { capture, firstLine, type Input, type PageSession } from './render-page.js';

/** One picture to take. */
export interface BatchItem {
  /** What it is, for its lines. */
  label: string;
  /** Where the picture goes (.png, or .svg for the outline's lines). */
  out: string;
  /** Found before the browser: the item is reported failed and skipped. */
  failed?: string;
  /** Shown on the group's page by the hook; undefined: the group's URL shows it. */
  pick?: { player: string; skin: string } | { model: string };
  /** The frame a model is held at (`--frame`). */
  frame?: number;
  /** The packs and folders it came from, and its files in them, for the report. */
  sources?: readonly string[];
  files?: readonly string[];
}

/** Items sharing one content: served once, loaded once. */
export interface BatchGroup {
  /** Files to serve for it. */
  files: Input;
  /** The page's URL query that loads the content. */
  query: URLSearchParams;
  /** The player the query shows, with its default skin: that item needs no second showing. */
  shows?: string;
  items: BatchItem[];
}

/** What became of one item. */
export interface ItemResult {
  label: string;
  out: string;
  ok: boolean;
  /** The failure's line, for one that failed. */
  error?: string;
  /** Milliseconds from asking for it to its file written (0 for one failed before). */
  ms: number;
  /** The page's diagnostics for what it showed (codes and messages). */
  diagnostics: { code: string; message: string }[];
  /** The packs and folders it came from, and its files in them. */
  sources: readonly string[];
  files: readonly string[];
}

/** How the items are written and said. */
export interface BatchOptions {
  width: number;
  height: number;
  /** A progress line per item on stderr (a terminal). */
  progress: boolean;
  /** PNGs keep the page's alpha (background=transparent): no page background under them. */
  transparent?: boolean;
  /**
   * Makes the item's files from what the page shows instead of writing its screenshot (a
   * sprite sheet, an icon): the `wrote` lines, or the failure's line.
   */
  write?: (session: PageSession, item: BatchItem) => Promise<string[] | string>;
}

type Hooked = {
  md3toon?: {
    showPick(pick: PickRequest): Promise<PickShown>;
    picture(request: PictureRequest): Promise<PickShown>;
    coverage(): number;
    viewer: { shown?: { diagnostics: PageDiagnostic[] } };
  };
};

/** The frame an item is held at, as a pick request says it. */
function frameOf(item: BatchItem): { frame?: number } {
  return item.frame !== undefined ? { frame: item.frame } : {};
}

/** Stops the page's animation loop (what the page shows stays on screen). */
async function stopDrawingLoop(session: PageSession): Promise<void> {
  await session.page
    .evaluate(() =>
      (
        window as unknown as { md3toon?: { renderer: { setAnimationLoop(f: null): void } } }
      ).md3toon?.renderer.setAnimationLoop(null),
    )
    .catch(() => undefined);
}

/**
 * The share of the picture the model covers: the page draws it once more and reads it back (no
 * PNG decoding here); 1 where the page cannot say, so that a page without the hook is not blank.
 */
async function drawnCoverage(session: PageSession): Promise<number> {
  return session.page
    .evaluate(() => (window as unknown as Hooked).md3toon?.coverage() ?? 1)
    .catch(() => 1);
}

/** The diagnostics of what the page shows. */
async function shownDiagnostics(session: PageSession): Promise<ItemResult['diagnostics']> {
  return session.page
    .evaluate(() =>
      ((window as unknown as Hooked).md3toon?.viewer.shown?.diagnostics ?? []).map((d) => ({
        code: d.code,
        message: d.message,
      })),
    )
    .catch(() => []);
}

/**
 * Takes every item of `groups` on `session`, writing each picture and a `wrote` line on
 * stdout; each failure is one line on stderr. Never throws for an item.
 */
export async function runBatch(
  session: PageSession,
  groups: readonly BatchGroup[],
  io: CLIIO,
  options: BatchOptions,
): Promise<ItemResult[]> {
  const results: ItemResult[] = [];
  const total = groups.reduce((n, g) => n + g.items.length, 0);
  const say = (result: ItemResult) => {
    results.push(result);
    if (!result.ok) {
      io.stderr(
        `${PROGRAM}: ${printable(result.label)}: ${printable((result.error ?? '').replace(/\s*[\r\n]+\s*/g, ' '))}\n`,
      );
    } else if (options.progress) {
      io.stderr(
        `[${results.length}/${total}] ${printable(result.label)}: ${(result.ms / 1000).toFixed(2)} s\n`,
      );
    }
  };
  for (const group of groups) {
    for (const [path, read] of group.files) session.input.set(path, read);
    const url = `${session.origin}/?${group.query}`;
    let loaded = false;
    for (const [index, item] of group.items.entries()) {
      const base = {
        label: item.label,
        out: item.out,
        diagnostics: [],
        sources: item.sources ?? [],
        files: item.files ?? [],
      };
      if (item.failed !== undefined) {
        say({ ...base, ok: false, error: item.failed, ms: 0 });
        continue;
      }
      if (session.closed) {
        say({ ...base, ok: false, error: 'the browser closed (an item before broke it)', ms: 0 });
        continue;
      }
      const t0 = performance.now();
      const svg = /\.svg$/i.test(item.out);
      let diagnostics: ItemResult['diagnostics'] = [];
      const kind = svg ? 'svg' : 'png';
      let shot: Buffer | string = 'nothing shown';
      const { pick } = item;
      /** What share of the picture the model covers, as the page drew it (a pick's, measured there). */
      let covered: number | undefined;
      // The page's own PNG of an opaque canvas: the screenshot's pixels, without its round trip.
      const png = !svg && !options.transparent;
      // The page's PNG is all this side takes of the picture (no sheet drawn of the view after
      // it): the page may show and draw the next pick while this one is taken.
      const whole = png && options.write === undefined;
      // Built by the page while the GPU draws this item and this side takes it: the next two
      // items of the content, so that the page is always building one.
      const next = group.items
        .slice(index + 1)
        .filter((i) => i.failed === undefined)
        .slice(0, 2)
        .flatMap((i) => (i.pick ? [{ ...i.pick, ...frameOf(i) }] : []));
      /** Takes what the page drew: its diagnostics and coverage; its PNG, or where to shoot it. */
      const took = (shown: PickShown): Buffer | PickShown['view'] => {
        diagnostics = shown.diagnostics;
        covered = shown.coverage;
        return shown.png !== undefined ? Buffer.from(shown.png, 'base64') : shown.view;
      };
      /** An evaluate's failure as its line. */
      const failure = (error: unknown) =>
        firstLine(error).replace(/^page\.evaluate: (Error: )?/, '');
      let shownAlready = false;
      if (!loaded || pick === undefined) {
        // What the group's URL shows is the item's picture, unless the item picks another.
        shownAlready =
          pick === undefined ||
          ('player' in pick && pick.player === group.shows && pick.skin === 'default');
        // The picks after this one read aside (this side's server answers them).
        const asked: PictureRequest = shownAlready
          ? { png, next, readAside: next.length > 0, ...(whole ? { drawNext: true } : {}) }
          : {
              next: [{ ...pick, ...frameOf(item) }, ...next.slice(0, 1)],
              readAside: true,
              // Nothing of this picture is taken: the item's own pick is drawn next, at once.
              ...(whole ? { drawNext: true } : {}),
            };
        // The page's still picture once it is ready (an SVG is the page's export of its view).
        const still = svg
          ? undefined
          : async (): Promise<string | PickShown['view'] | Buffer | undefined> => {
              try {
                const shown = await session.page.evaluate(
                  (r) => (window as unknown as Hooked).md3toon?.picture(r),
                  asked,
                );
                if (!shown) return undefined;
                const picture = took(shown);
                // Loaded: the item's own pick is shown and drawn next.
                return shownAlready ? picture : Buffer.alloc(0);
              } catch (error) {
                return failure(error);
              }
            };
        shot = await capture(session.page, url, kind, undefined, options.transparent, still);
        loaded = typeof shot !== 'string';
        // Without the page's still picture (an SVG): its diagnostics asked for, its frames
        // stopped. The page draws every frame for a viewer; a still picture needs one draw per
        // pick (showPick draws it), and the loop would take the CPU from the pictures after it.
        if (loaded && covered === undefined) {
          diagnostics = await shownDiagnostics(session);
          if (group.items.length > 1) await stopDrawingLoop(session);
        }
      }
      if (loaded && pick !== undefined && !shownAlready) {
        const asked: PickRequest = {
          ...pick,
          ...frameOf(item),
          ...(png ? { png: true } : {}),
          ...(whole ? { drawNext: true } : {}),
          next,
          readAside: true,
        };
        const show = async (): Promise<string | PickShown['view'] | Buffer> => {
          try {
            const shown = await session.page.evaluate(
              (p) => (window as unknown as Hooked).md3toon?.showPick(p),
              asked,
            );
            return shown ? took(shown) : 'the page has no showPick hook';
          } catch (error) {
            return failure(error);
          }
        };
        shot = await capture(session.page, show, kind, undefined, options.transparent);
      }
      const fail = (error: string) =>
        say({ ...base, ok: false, error, ms: performance.now() - t0, diagnostics });
      if (typeof shot === 'string') {
        fail(shot);
        continue;
      }
      covered ??= svg ? undefined : await drawnCoverage(session);
      if (svg ? !shot.includes('<path') : (covered ?? 0) < 0.001) {
        fail(
          svg
            ? 'no outline in view: the SVG would be empty (is --outline none?)'
            : 'the rendered image is blank (nothing in view)',
        );
        continue;
      }
      if (options.write) {
        const wrote = await options.write(session, item);
        if (typeof wrote === 'string') {
          fail(wrote);
          continue;
        }
        for (const line of wrote) io.stdout(`wrote ${line}\n`);
        say({ ...base, ok: true, ms: performance.now() - t0, diagnostics });
        continue;
      }
      try {
        await mkdir(dirname(item.out), { recursive: true });
        await writeFile(item.out, shot);
      } catch (error) {
        // One line, never a stack trace: no permission, a full disk.
        fail(`cannot write ${item.out}: ${messageOf(error)}`);
        continue;
      }
      io.stdout(`wrote ${item.out} (${options.width}x${options.height})\n`);
      say({ ...base, ok: true, ms: performance.now() - t0, diagnostics });
    }
    for (const path of group.files.keys()) session.input.delete(path);
  }
  return results;
}
