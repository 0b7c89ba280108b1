/**
 * `md3-toon render`: the page's own pipeline in headless Chromium (WebGL2 on SwiftShader when
 * there is no GPU), screenshotted to PNGs. Input is parsed here first and output paths checked,
 * so bad input or a bad path fails with one line before any browser starts; then one browser
 * and one page take every picture of the call (batch.ts).
 */
import { existsSync } from 'node:fs';
import { access, constants, readFile, stat, writeFile } from 'node:fs/promises';
import { basename, dirname, extname, join, resolve } from 'node:path';
import { parseArgs } from 'node:util';
import { messageOf } from '../formats/error.js';
import { isPresetName, PRESET_EXPECTED } from '../view/presets.js';
import { presetsHelp } from '../view/presets-docs.js';
import { PRESET_PARAMETER, readSettings, SETTINGS, type SettingKey } from '../view/settings.js';
import { settingsHelp, wrap } from '../view/settings-docs.js';
import { type BatchGroup, type ItemResult, runBatch } from './batch.js';
import { CHROMIUM_PATH } from './chromium.js';
import {
  type CLIIO,
  EXIT_INPUT,
  EXIT_OK,
  EXIT_USAGE,
  isFileSync,
  isParseArgsError,
  PROGRAM,
  printable,
  readInputFile,
  UsageError,
  userMessage,
} from './common.js';
import { contactSheet } from './contact-sheet.js';
import { readAllAside } from './plan-aside.js';
import { CLI_SETTINGS, readInput, SETTING_FLAGS } from './render-input.js';
import { APP_DIR, loadPlaywright, PageSession, type SessionTimings } from './render-page.js';
import { buildReport, formatReportSummary } from './report.js';
import {
  animationFlags,
  companions,
  SHEET_STRING_OPTIONS,
  SHEET_USAGE,
  sheetMode,
  writeSheet,
} from './sheets.js';

export {
  capture,
  type Input,
  loadPlaywright,
  NO_PLAYWRIGHT,
  requestPath,
  serve,
} from './render-page.js';

export const RENDER_USAGE = `Usage: md3-toon render [--pak PACK]... <model> --out file.png|file.svg [options]
       md3-toon render [--pak PACK]... <model>... --out-dir DIR [options]
       md3-toon render [--pak PACK]... <pk3 | game folder>... --all --out-dir DIR [options]
       md3-toon render ... --turntable N | --animation NAME [--frames N] [--directions D] | --icon
  <model>: file.md3, archive.pk3:path.md3, or a player: archive.pk3:models/players/NAME
  or a models/players/NAME folder (legs, torso and head assembled on their tags);
  game-folder:path.md3 and game-folder:models/players/NAME from a game folder (baseoa/, a mod
  folder: its .pk3 files and .pk3dir folders in name order, later over earlier, its loose
  files over all of them, as the game mounts it);
  a bare archive.pk3 or game folder: its first player, else its first model (as the page shows
  it), said on stderr. A model's shaders and images are looked up in the same content.
  --pak PACK                    a .pk3, .pk3dir or game folder mounted under <model>'s content;
                                repeat it: each later one, and <model>'s own, overrides earlier
  --out FILE                    a .png picture, or a .svg of the outline's visible lines
  --out-dir DIR                 an existing folder: each <model>'s picture is DIR/NAME.png (NAME:
                                the player, or the model's path without .md3); all in one browser
  --all                         every player of each <pk3 | game folder>, its default skin, to
                                DIR/NAME.png; the content read once, one page for all of them
  --skins default|all           with --all: each skin of each player, to DIR/NAME_SKIN.png
  --models                      with --all: every other model too, to DIR/its/path.png
  --sheet FILE.png              with --out-dir: a contact sheet of every picture written, each
                                named under it (a thumbnail sheet of a pack with --all)
  --report FILE.json            per picture: the files it came from, render time, diagnostics,
                                missing textures and skins; and a summary of it on stderr
  --width N --height N          image size in pixels (default 512 x 512); a sheet's cell size
  --preset NAME                 a look (below) as the base: the settings flags given override it
  --transparent                 --background transparent: a PNG with alpha 0 where nothing is drawn
${SHEET_USAGE}  -h, --help                    print this help
Drawing settings (the page's URL parameters and <md3-viewer>'s attributes of the same names):
${settingsHelp()}Presets (--preset NAME; the page's preset=NAME):
${presetsHelp()}${wrap(`Older names still accepted: ${CLI_SETTINGS.flatMap((k) => SETTINGS[k].flagAliases.map((a) => `--${a} (--${SETTINGS[k].name})`)).join(', ')}.`, '', 0, 100).join('\n')}
A picture that fails is said in one line and the others go on; the exit code is then 1.
Output paths are checked before any browser starts (exit code 2). On a terminal, a progress
line per picture on stderr. Chromium: /usr/bin/chromium, or CHROMIUM_PATH.
`;

const STRING_OPTIONS = [
  'out',
  'out-dir',
  'skins',
  'report',
  'sheet',
  'width',
  'height',
  PRESET_PARAMETER,
  ...SHEET_STRING_OPTIONS,
  ...SETTING_FLAGS.keys(),
] as const;

/**
 * The page's query for the settings flags given: each under the setting's name. The values are
 * checked as the page reads them; an invalid one is a usage error naming the flag as given.
 * @throws UsageError
 */
export function settingsQuery(
  values: Record<string, string | boolean | undefined>,
): URLSearchParams {
  const given = new Map<SettingKey, string>();
  for (const [flag, key] of SETTING_FLAGS) {
    // The name before its older names, as readSettings reads them: the value checked is sent.
    if (typeof values[flag] === 'string' && !given.has(key)) given.set(key, flag);
  }
  const query = new URLSearchParams();
  readSettings(
    (name) => {
      const value = values[name];
      return typeof value === 'string' ? value : undefined;
    },
    {
      face: 'cli',
      warn: (message, invalid) => {
        throw new UsageError(
          invalid
            ? `render: --${invalid.given} ${JSON.stringify(invalid.text)}: expected ${invalid.expected}`
            : `render: ${message}`,
        );
      },
    },
  );
  const preset = values[PRESET_PARAMETER];
  if (typeof preset === 'string') query.set(PRESET_PARAMETER, preset.trim());
  for (const [key, flag] of given) query.set(SETTINGS[key].name, values[flag] as string);
  return query;
}

function size(value: string | undefined, name: string, fallback: number): number {
  if (value === undefined) return fallback;
  if (!/^[0-9]+$/.test(value) || Number(value) < 16 || Number(value) > 4096) {
    throw new UsageError(
      `render: --${name} wants a whole number of pixels in 16..4096, got "${value}"`,
    );
  }
  return Number(value);
}

async function isFolder(path: string): Promise<boolean> {
  return stat(path).then(
    (s) => s.isDirectory(),
    () => false,
  );
}

const writable = (path: string) =>
  access(path, constants.W_OK).then(
    () => true,
    () => false,
  );

/** Why pictures cannot go into `dir`, or undefined. */
async function outDirProblem(dir: string): Promise<string | undefined> {
  const found = await stat(dir).catch(() => undefined);
  if (!found) return `--out-dir ${dir}: no such folder`;
  if (!found.isDirectory()) return `--out-dir ${dir} is a file: give a folder`;
  if (!(await writable(dir))) return `cannot write in --out-dir ${dir}: no permission`;
  return undefined;
}

/** Why the picture cannot be written to `out`, or undefined. */
async function outFileProblem(out: string, flag = 'out'): Promise<string | undefined> {
  const found = await stat(out).catch(() => undefined);
  if (found?.isDirectory()) {
    return `--${flag} ${out} is a folder: give a file name such as ${flag === 'out' ? 'picture.png' : 'report.json'}`;
  }
  const folder = dirname(resolve(out));
  if (!(await isFolder(folder))) return `cannot write --${flag} ${out}: no folder ${dirname(out)}`;
  if (!(await writable(found ? out : folder)))
    return `cannot write --${flag} ${out}: no permission`;
  return undefined;
}

export async function render(args: string[], io: CLIIO): Promise<number> {
  let parsed: ReturnType<typeof parseRenderArgs>;
  try {
    parsed = parseRenderArgs(args);
  } catch (error) {
    if (isParseArgsError(error)) throw new UsageError(`render: ${error.message.split('. ')[0]}`);
    throw error;
  }
  const { values, positionals } = parsed;
  if (values.help) {
    io.stdout(RENDER_USAGE);
    return EXIT_OK;
  }
  const {
    pak,
    all,
    models,
    skins,
    'out-dir': outDir,
    report,
    transparent,
    sheet: contact,
    turntable: _turntable,
    columns: _columns,
    animation: _animation,
    frames: _frames,
    directions: _directions,
    icon: _icon,
    ...given
  } = values;
  const preset = given[PRESET_PARAMETER];
  if (preset !== undefined && !isPresetName(preset.trim())) {
    throw new UsageError(`render: --preset ${JSON.stringify(preset)}: expected ${PRESET_EXPECTED}`);
  }
  if (transparent && given.background !== undefined) {
    throw new UsageError(
      'render: --transparent is --background transparent: give one of them, not both',
    );
  }
  const mode = sheetMode(values);
  // A bake's animation is the legs' or the torso's setting: checked and served as those are.
  const flags = {
    ...given,
    ...(transparent ? { background: 'transparent' } : {}),
    ...animationFlags(mode),
  };
  const paks = pak ?? [];
  if (positionals.length === 0) {
    throw new UsageError(`render: give a model${all ? ' (a .pk3 or game folder with --all)' : ''}`);
  }
  const batch = outDir !== undefined || all === true || positionals.length > 1;
  if (batch && values.out !== undefined) {
    throw new UsageError('render: --out names one picture; give --out-dir DIR for several');
  }
  if (batch && outDir === undefined) {
    throw new UsageError(
      `render: ${all ? '--all' : 'several models'} want --out-dir DIR (a folder for the pictures)`,
    );
  }
  if (!batch && !values.out) throw new UsageError('render: --out file.png is required');
  if (contact !== undefined) {
    if (!batch)
      throw new UsageError('render: --sheet gathers several pictures: give --out-dir DIR');
    if (mode !== undefined && mode.kind !== 'icon') {
      throw new UsageError('render: --sheet gathers pictures and icons, not sprite sheets');
    }
    if (!/\.png$/i.test(contact)) throw new UsageError('render: --sheet writes a .png: FILE.png');
  }
  if (skins !== undefined && skins !== 'all' && skins !== 'default') {
    throw new UsageError(`render: --skins takes default or all, not "${skins}"`);
  }
  if ((skins !== undefined || models) && !all) {
    throw new UsageError(`render: --${models ? 'models' : 'skins'} goes with --all`);
  }
  if (all && values.skin !== undefined) {
    throw new UsageError('render: --skin picks one skin of one player; with --all, --skins all');
  }
  // The page would take its default for a bad value, with a warning: here it is an error.
  // --strokes names image files here: the page reads them where the CLI serves them.
  const strokeFiles = typeof values.strokes === 'string' ? values.strokes.split(',') : [];
  const strokePaths = strokeFiles.map(
    (file, i) => `/__input/strokes/${i}${extname(file.trim()).toLowerCase()}`,
  );
  const query = settingsQuery({
    ...flags,
    ...(strokeFiles.length > 0 ? { strokes: strokePaths.join(',') } : {}),
  });
  query.set('render', '1');
  // The game's icons are 64 x 64.
  const width = size(values.width, 'width', mode?.kind === 'icon' ? 64 : 512);
  const height = size(values.height, 'height', mode?.kind === 'icon' ? 64 : 512);
  const frame = query.has('frame') ? Number(query.get('frame')) : undefined;
  const line = (what: string, message: string) =>
    io.stderr(
      `${PROGRAM}: ${printable(what)}: ${printable(message.replace(/\s*[\r\n]+\s*/g, ' '))}\n`,
    );
  const fail = (message: string) => {
    line(positionals.join(' '), message);
    return EXIT_INPUT;
  };
  const failOutput = (message: string) => {
    io.stderr(`${PROGRAM}: render: ${printable(message)}\n`);
    return EXIT_USAGE;
  };

  // Said before any content is read or browser starts: the pictures would have nowhere to go.
  const problem =
    outDir !== undefined ? await outDirProblem(outDir) : await outFileProblem(values.out ?? '');
  if (problem) return failOutput(problem);
  for (const companion of outDir === undefined ? companions(values.out ?? '', mode) : []) {
    const beside = await outFileProblem(companion);
    if (beside) return failOutput(beside);
  }
  const reportProblem = report === undefined ? undefined : await outFileProblem(report, 'report');
  if (reportProblem) return failOutput(reportProblem);
  const sheetProblem = contact === undefined ? undefined : await outFileProblem(contact, 'sheet');
  if (sheetProblem) return failOutput(sheetProblem);
  const t0 = performance.now();
  /** The browser and its page, or why not (one line). */
  const startSession = async (): Promise<PageSession | string> => {
    if (!existsSync(join(APP_DIR, 'index.html'))) {
      return `the page is not built (${APP_DIR}): run npm run build`;
    }
    const executablePath = CHROMIUM_PATH;
    if (!existsSync(executablePath)) {
      return `Chromium not found at ${executablePath}: install Debian's chromium or set CHROMIUM_PATH`;
    }
    const strokes = new Map<string, () => Promise<Uint8Array>>();
    for (const [i, file] of strokeFiles.entries()) {
      const path = file.trim();
      if (!isFileSync(path)) return `--strokes: no image file ${path}`;
      strokes.set(strokePaths[i], () => readInputFile(path));
    }
    const playwright = await loadPlaywright();
    if (typeof playwright === 'string') return playwright;
    const session = await PageSession.open(playwright, executablePath, width, height);
    if (typeof session !== 'string')
      for (const [path, read] of strokes) session.input.set(path, read);
    return session;
  };
  // Several pictures: the browser starts while their content is read and checked (a single
  // picture's input is checked first, so that bad input never starts one).
  // Caught at once: a failure is said when the pictures need the browser, never unhandled.
  const start = () => startSession().catch((error: unknown) => messageOf(error));
  const prefixOf = (i: number) => (positionals.length > 1 ? `/__input/${i}` : '/__input');
  // --all: each content's checks begin on a worker thread first, so that they run while this
  // thread loads Playwright (synchronously) and the browser starts.
  const planned = all
    ? positionals.map((arg, i) => {
        const read = readAllAside({
          arg,
          values: flags,
          paks,
          options: {
            skins: skins === 'all' ? 'all' : 'default',
            models: models === true,
            prefix: prefixOf(i),
            files: report !== undefined,
          },
        });
        // Said when its turn comes (renderItems), never unhandled before.
        read.catch(() => {});
        return read;
      })
    : [];
  let opened: Promise<PageSession | string> | undefined = batch ? start() : undefined;
  try {
    return await renderItems();
  } finally {
    const session = await opened;
    if (session !== undefined && typeof session !== 'string') await session.close();
  }

  /** The batch's pictures gathered in one sheet (--sheet), said on stdout; false if it failed. */
  async function writeContactSheet(
    session: PageSession,
    path: string,
    results: readonly ItemResult[],
  ): Promise<boolean> {
    const pictures = [];
    for (const r of results) {
      if (!r.ok || !/\.png$/i.test(r.out)) continue;
      try {
        pictures.push({ png: await readFile(r.out), label: basename(r.out, extname(r.out)) });
      } catch (error) {
        line(r.out, `cannot read it back for --sheet: ${messageOf(error)}`);
      }
    }
    // The pictures' own background (checked already by settingsQuery) between and under them.
    const flagValues: Record<string, unknown> = flags;
    const { background } = readSettings(
      (name) => (typeof flagValues[name] === 'string' ? (flagValues[name] as string) : undefined),
      { face: 'cli', warn: () => {} },
    );
    const drawn = await contactSheet(session, pictures, { background });
    if (typeof drawn === 'string') {
      line(path, drawn);
      return false;
    }
    try {
      await writeFile(path, drawn.png);
    } catch (error) {
      line(path, `cannot write --sheet: ${messageOf(error)}`);
      return false;
    }
    const { width: w, height: h, columns, rows } = drawn.layout;
    io.stdout(`wrote ${path} (${w}x${h}: ${pictures.length} pictures, ${columns} x ${rows})\n`);
    return true;
  }

  async function renderItems(): Promise<number> {
    const groups: BatchGroup[] = [];
    /** Items that failed before their content could be read (a pack that does not open). */
    const unreadResults: ItemResult[] = [];
    const groupQuery = (own: Record<string, string>) => {
      const q = new URLSearchParams(query);
      for (const [key, value] of Object.entries(own)) q.set(key, value);
      // A picture of a moment: players stand at time 0 unless --time says otherwise.
      if (own.player && !q.has('time')) q.set('time', '0');
      // And a model from content at frame 0 unless --frame says, as a bare .md3 is.
      if (own.model?.endsWith('/archive.pk3') && !own.player && !q.has('frame'))
        q.set('frame', '0');
      return q;
    };
    for (const [i, arg] of positionals.entries()) {
      const prefix = prefixOf(i);
      try {
        if (all) {
          const content = await planned[i];
          for (const problem of content.problems) io.stderr(`${PROGRAM}: ${printable(problem)}\n`);
          groups.push({
            files: content.input,
            query: groupQuery(content.query),
            ...(content.query.player !== undefined ? { shows: content.query.player } : {}),
            items: content.items.map((item) => ({
              label: positionals.length > 1 ? `${arg}:${item.label}` : item.label,
              out: join(outDir ?? '.', `${item.name}.png`),
              pick: item.pick,
              ...(item.failed !== undefined ? { failed: item.failed } : {}),
              ...(frame !== undefined ? { frame } : {}),
              sources: content.sources,
              ...(item.files ? { files: item.files } : {}),
            })),
          });
          continue;
        }
        const served = await readInput(arg, flags, paks, prefix);
        for (const problem of served.problems) io.stderr(`${PROGRAM}: ${printable(problem)}\n`);
        if (served.chose) line(arg, served.chose);
        const out = outDir !== undefined ? join(outDir, `${served.name}.png`) : (values.out ?? '');
        groups.push({
          files: served.input,
          query: groupQuery(served.query),
          items: [{ label: arg, out }],
        });
      } catch (error) {
        if (error instanceof UsageError) throw error;
        const message = userMessage(error) ?? messageOf(error);
        line(arg, message);
        unreadResults.push({
          label: arg,
          out: '',
          ok: false,
          error: message,
          ms: 0,
          diagnostics: [],
          sources: [],
          files: [],
        });
      }
    }
    if (!batch && unreadResults.length > 0) return EXIT_INPUT;
    const outs = new Map<string, string>();
    if (contact !== undefined) outs.set(resolve(contact), '--sheet');
    for (const item of groups.flatMap((g) => g.items)) {
      const key = resolve(item.out);
      const other = outs.get(key);
      if (other !== undefined) {
        return failOutput(`${other} and ${item.label} would both be written to ${item.out}`);
      }
      outs.set(key, item.label);
    }
    const finish = async (results: ItemResult[], session?: SessionTimings): Promise<number> => {
      const all = [...unreadResults, ...results];
      if (report !== undefined) {
        const doc = buildReport(all, session, performance.now() - t0);
        try {
          await writeFile(report, `${JSON.stringify(doc, null, 2)}\n`);
        } catch (error) {
          line(report, `cannot write --report: ${messageOf(error)}`);
          return EXIT_INPUT;
        }
        io.stderr(formatReportSummary(doc));
      }
      return all.every((r) => r.ok) ? EXIT_OK : EXIT_INPUT;
    };
    if (!groups.some((g) => g.items.some((item) => item.failed === undefined))) {
      // Nothing left to render: say what failed without starting a browser.
      const results: ItemResult[] = [];
      for (const item of groups.flatMap((g) => g.items)) {
        line(item.label, item.failed ?? '');
        results.push({
          label: item.label,
          out: item.out,
          ok: false,
          error: item.failed ?? '',
          ms: 0,
          diagnostics: [],
          sources: item.sources ?? [],
          files: item.files ?? [],
        });
      }
      return finish(results);
    }
    opened ??= start();
    const session = await opened;
    if (typeof session === 'string') return fail(session);
    const results = await runBatch(session, groups, io, {
      width,
      height,
      transparent:
        readSettings((n) => query.get(n), { face: 'url', warn: () => {} }).background ===
        'transparent',
      progress: io.progress === true,
      ...(mode ? { write: (s, item) => writeSheet(s, item, mode, { width, height }) } : {}),
    });
    if (contact !== undefined && !(await writeContactSheet(session, contact, results))) {
      return EXIT_INPUT;
    }
    return finish(results, session.timings);
  }
}

function parseRenderArgs(args: string[]) {
  return parseArgs({
    args,
    allowPositionals: true,
    strict: true,
    options: {
      ...Object.fromEntries(STRING_OPTIONS.map((name) => [name, { type: 'string' as const }])),
      pak: { type: 'string', multiple: true },
      all: { type: 'boolean' },
      models: { type: 'boolean' },
      transparent: { type: 'boolean' },
      icon: { type: 'boolean' },
      help: { type: 'boolean', short: 'h' },
    } as Record<(typeof STRING_OPTIONS)[number], { type: 'string' }> & {
      pak: { type: 'string'; multiple: true };
      all: { type: 'boolean' };
      models: { type: 'boolean' };
      transparent: { type: 'boolean' };
      icon: { type: 'boolean' };
      help: { type: 'boolean'; short: 'h' };
    },
  });
}
