import { readFileSync } from 'node:fs';
import { parseArgs } from 'node:util';
import { messageOf } from '../formats/error.js';
import { diagnoseLODs, type MD3Diagnostic } from '../formats/md3/diagnostics.js';
import { parseMD3 } from '../formats/md3/read.js';
import type { MD3Model } from '../formats/md3/types.js';
import { normalizePK3Path, PK3Archive } from '../formats/pk3.js';
import {
  type CLIIO,
  EXIT_INPUT,
  EXIT_OK,
  EXIT_USAGE,
  isArchive,
  isArchiveFile,
  isFileSync,
  isFolderSync,
  isParseArgsError,
  PROGRAM,
  printable,
  readInputFile,
  splitTarget,
  UsageError,
  userMessage,
} from './common.js';
import { readPlayer } from './content-input.js';
import { openStack, pickIn, type Stack } from './content-stack.js';
import {
  formatSummary,
  formatSummaryJSON,
  groupLODs,
  type ModelSummary,
  type SummaryOptions,
  summarizeModel,
} from './inspect.js';
import { formatPlayer, type PlayerSummary, summarizePlayer } from './inspect-player.js';
import { render } from './render.js';

export { type CLIIO, EXIT_INPUT, EXIT_OK, EXIT_USAGE, splitTarget, type Target } from './common.js';

export const USAGE = `Usage: md3-toon <command> [options]

Commands:
  inspect <target>...   summarise MD3 models and players
  render <target>...    draw models or players cel-shaded or sketched to PNGs, one or a
                        whole pack's players in one browser (md3-toon render --help)
  help                  print this help
  --version             print md3-toon's version

A target is one of:
  file.md3                          one model
  archive.pk3                       every .md3 in the archive, sorted by path
  archive.pk3:path/in/archive.md3   one member (case-insensitive, "\\" equals "/")
  archive.pk3:models/players/NAME   a player: parts, skins, LODs, animations
  folder/models/players/NAME        the same from a folder
  game-folder                       a game folder (baseoa/, a mod folder): every .md3 in it
  game-folder:path/in/it.md3        one model of a game folder
  game-folder:models/players/NAME   a player of a game folder, and the pack each file came from
A game folder's .pk3 files and .pk3dir folders are mounted in name order, each later one over
the earlier ones, and its loose files over all of them, as the game does.
A path that exists as a file or folder is always taken whole, so names containing ":" work.

Options for inspect:
  --json          one JSON document per model, one per line (JSON Lines)
  --vertices N    list the first N vertices of frame 0 of each surface (firstVertices)
  --pak PACK      mount a .pk3, .pk3dir or game folder under each target's content;
                  repeat it: later ones, and the target itself, override earlier ones
  --large-models  read models past the format's maxima (1024 frames, 32 surfaces, 4096
                  vertices, 8192 triangles), which are refused otherwise
  -h, --help      print this help

Exit status: 0 success, 1 an input could not be read or parsed (one line on stderr per
failure; the models that could be read are still printed), 2 usage error.
`;

/** Collects the results of one run: output in order, and whether any input failed. */
class Reporter {
  failed = false;
  #count = 0;
  readonly #io: CLIIO;
  readonly #json: boolean;

  constructor(io: CLIIO, json: boolean) {
    this.#io = io;
    this.#json = json;
  }

  player(summary: PlayerSummary): void {
    this.#io.stdout(
      this.#json
        ? `${JSON.stringify(summary)}\n`
        : `${this.#count > 0 ? '\n' : ''}${formatPlayer(summary)}`,
    );
    this.#count++;
  }

  model(summary: ModelSummary): void {
    if (this.#json) {
      this.#io.stdout(formatSummaryJSON(summary));
    } else {
      this.#io.stdout(`${this.#count > 0 ? '\n' : ''}${formatSummary(summary)}`);
    }
    this.#count++;
  }

  error(label: string, message: string): void {
    this.failed = true;
    this.#io.stderr(
      `${PROGRAM}: ${printable(label)}: ${printable(message.replace(/\s*[\r\n]+\s*/g, ' '))}\n`,
    );
  }
}

/** What inspect reads with: the summary's options, and whether large models are read. */
interface InspectOptions extends SummaryOptions {
  readonly largeModels: boolean;
}

/** Runs `fn`; a user-facing error is reported under `label`, anything else is a bug and rethrown. */
function attempt<T>(report: Reporter, label: string, fn: () => T): T | undefined {
  try {
    return fn();
  } catch (error) {
    const message = userMessage(error);
    if (message === undefined) throw error;
    report.error(label, message);
    return undefined;
  }
}

async function readInput(report: Reporter, label: string, path: string) {
  try {
    return await readInputFile(path);
  } catch (error) {
    const message = userMessage(error);
    if (message === undefined) throw error;
    report.error(label, message);
    return undefined;
  }
}

/** The LOD findings for `base` among an archive's members; LODs that fail to parse are left out. */
function archiveLODDiagnostics(
  archive: PK3Archive,
  basePath: string,
  base: MD3Model,
  options: InspectOptions,
): MD3Diagnostic[] {
  const paths = archive.list('.md3').map((e) => e.path);
  const group = groupLODs(paths).find((g) => g.base === basePath);
  if (group === undefined || group.lods.length === 0) return [];
  const lods: MD3Model[] = [];
  for (const path of group.lods) {
    try {
      lods.push(parseMD3(archive.read(path), { largeModels: options.largeModels }));
    } catch (error) {
      if (userMessage(error) === undefined) throw error;
    }
  }
  return diagnoseLODs(base, lods);
}

function inspectArchive(
  report: Reporter,
  label: string,
  bytes: Uint8Array,
  options: InspectOptions,
): Promise<void> {
  const archive = attempt(report, label, () => PK3Archive.open(bytes));
  if (archive === undefined) return Promise.resolve();
  const entries = archive.list('.md3');
  const byPath = new Map(entries.map((e) => [e.path, e]));
  return inspectModels(
    report,
    label,
    entries.map((e) => e.path),
    async (path) => archive.read(path),
    (path) => `${label}:${byPath.get(path)?.name ?? path}`,
    options,
  );
}

/** Every model of `paths` (in path order), each with its LOD findings; errors reported as met. */
async function inspectModels(
  report: Reporter,
  label: string,
  unsorted: readonly string[],
  read: (path: string) => Promise<Uint8Array>,
  memberLabel: (path: string) => string,
  options: InspectOptions,
): Promise<void> {
  const paths = [...unsorted].sort((a, b) => (a < b ? -1 : a > b ? 1 : 0));
  if (paths.length === 0) {
    report.error(label, 'the archive holds no .md3 files');
    return;
  }
  const parse = async (path: string) => {
    let bytes: Uint8Array;
    try {
      bytes = await read(path);
    } catch (error) {
      const message = userMessage(error);
      if (message === undefined) throw error;
      report.error(memberLabel(path), message);
      return undefined;
    }
    return attempt(report, memberLabel(path), () =>
      parseMD3(bytes, { largeModels: options.largeModels }),
    );
  };

  // Parse a group at a time so that at most one player part's models are in memory at once.
  const results = new Map<string, ModelSummary | undefined>();
  for (const group of groupLODs(paths)) {
    const base = await parse(group.base);
    const lods: MD3Model[] = [];
    for (const path of group.lods) {
      const lod = await parse(path);
      if (lod !== undefined) {
        lods.push(lod);
        results.set(path, summarizeModel(memberLabel(path), lod, options));
      } else {
        results.set(path, undefined);
      }
    }
    const lodDiagnostics = base !== undefined && lods.length > 0 ? diagnoseLODs(base, lods) : [];
    results.set(
      group.base,
      base && summarizeModel(memberLabel(group.base), base, options, lodDiagnostics),
    );
  }
  // Errors were reported as they happened; models come out in path order.
  for (const path of paths) {
    const summary = results.get(path);
    if (summary !== undefined) report.model(summary);
  }
}

/**
 * A target over a stack: a game folder, a player folder, or any target with `--pak`s under it.
 * Bare: a player folder's player, else every model of the stack; else the member it names.
 */
async function inspectStack(
  report: Reporter,
  arg: string,
  base: string,
  member: string,
  paks: readonly string[],
  options: InspectOptions,
): Promise<void> {
  let stack: Stack;
  let pick: ReturnType<typeof pickIn> | undefined;
  try {
    stack = await openStack([...paks, base], { largeModels: options.largeModels });
    if (member !== '' || stack.folderPlayer !== undefined) pick = pickIn(stack, member);
  } catch (error) {
    report.error(arg, userMessage(error) ?? messageOf(error));
    return;
  }
  for (const problem of stack.problems) report.error(arg, problem);
  const { vfs } = stack;
  if (pick === undefined) {
    await inspectModels(
      report,
      arg,
      vfs.list().filter((p) => p.endsWith('.md3')),
      (path) => vfs.read(path),
      (path) => `${base}:${path}`,
      options,
    );
    return;
  }
  if ('player' in pick) {
    try {
      const input = await readPlayer(stack, pick.player, undefined);
      report.player(await summarizePlayer(arg, input));
    } catch (error) {
      report.error(arg, userMessage(error) ?? messageOf(error));
    }
    return;
  }
  const path = pick.model;
  const label = `${base}:${path}`;
  let bytes: Uint8Array;
  try {
    bytes = await vfs.read(path);
  } catch (error) {
    report.error(label, userMessage(error) ?? messageOf(error));
    return;
  }
  const model = attempt(report, label, () => parseMD3(bytes, { largeModels: options.largeModels }));
  if (model === undefined) return;
  const group = groupLODs(vfs.list().filter((p) => p.endsWith('.md3'))).find(
    (g) => g.base === path,
  );
  const lods: MD3Model[] = [];
  for (const lod of group?.lods ?? []) {
    try {
      lods.push(parseMD3(await vfs.read(lod), { largeModels: options.largeModels }));
    } catch (error) {
      if (userMessage(error) === undefined) throw error;
    }
  }
  report.model(summarizeModel(label, model, options, lods.length ? diagnoseLODs(model, lods) : []));
}

async function inspectTarget(
  report: Reporter,
  arg: string,
  options: InspectOptions,
  paks: readonly string[],
) {
  const target = splitTarget(arg, isFileSync, isFolderSync);
  const base = target.kind === 'file' ? target.path : target.archive;
  const member = target.kind === 'member' ? target.member : '';
  if (
    paks.length > 0 &&
    target.kind === 'file' &&
    isFileSync(base) &&
    !(await isArchiveFile(base))
  ) {
    throw new UsageError(`inspect: --pak stacks packs under a .pk3 or folder; ${arg} is one .md3`);
  }
  if (
    paks.length > 0 ||
    isFolderSync(base) ||
    (target.kind === 'member' && !/\.md3$/i.test(target.member))
  ) {
    await inspectStack(report, arg, base, member, paks, options);
    return;
  }
  if (target.kind === 'file') {
    const bytes = await readInput(report, arg, target.path);
    if (bytes === undefined) return;
    if (isArchive(target.path, bytes)) {
      await inspectArchive(report, arg, bytes, options);
      return;
    }
    const model = attempt(report, arg, () => parseMD3(bytes, { largeModels: options.largeModels }));
    if (model !== undefined) report.model(summarizeModel(arg, model, options));
    return;
  }

  const bytes = await readInput(report, target.archive, target.archive);
  if (bytes === undefined) return;
  const archive = attempt(report, target.archive, () => PK3Archive.open(bytes));
  if (archive === undefined) return;
  const entry = archive.get(target.member);
  if (entry === undefined || entry.isDirectory) {
    report.error(arg, `no file "${normalizePK3Path(target.member)}" in the archive`);
    return;
  }
  const label = `${target.archive}:${entry.name}`;
  const model = attempt(report, label, () =>
    parseMD3(archive.read(entry), { largeModels: options.largeModels }),
  );
  if (model === undefined) return;
  const lodDiagnostics = archiveLODDiagnostics(archive, entry.path, model, options);
  report.model(summarizeModel(label, model, options, lodDiagnostics));
}

function parseVertices(value: string | undefined): number {
  if (value === undefined) return 0;
  if (!/^[0-9]+$/.test(value)) {
    throw new UsageError(`--vertices wants a whole number, got "${value}"`);
  }
  return Number(value);
}

async function inspect(args: string[], io: CLIIO): Promise<number> {
  let parsed: ReturnType<typeof parseInspectArgs>;
  try {
    parsed = parseInspectArgs(args);
  } catch (error) {
    if (isParseArgsError(error)) {
      // node:util's messages go on with advice about "--"; the first sentence is the point.
      const first = error.message.split('. ')[0];
      throw new UsageError(first.charAt(0).toLowerCase() + first.slice(1));
    }
    throw error;
  }
  const { values, positionals } = parsed;
  if (values.help) {
    io.stdout(USAGE);
    return EXIT_OK;
  }
  if (positionals.length === 0) throw new UsageError('inspect: no file given');
  const options: InspectOptions = {
    vertices: parseVertices(values.vertices),
    largeModels: values['large-models'] === true,
  };
  const report = new Reporter(io, values.json === true);
  for (const arg of positionals) await inspectTarget(report, arg, options, values.pak ?? []);
  return report.failed ? EXIT_INPUT : EXIT_OK;
}

function parseInspectArgs(args: string[]) {
  return parseArgs({
    args,
    allowPositionals: true,
    strict: true,
    options: {
      json: { type: 'boolean' },
      vertices: { type: 'string' },
      'large-models': { type: 'boolean' },
      pak: { type: 'string', multiple: true },
      help: { type: 'boolean', short: 'h' },
    },
  });
}

/** The package's version, from its package.json (beside dist/ and src/). */
export function version(): string {
  const manifest: unknown = JSON.parse(
    readFileSync(new URL('../../package.json', import.meta.url), 'utf8'),
  );
  const value = (manifest as { version?: unknown }).version;
  return typeof value === 'string' ? value : 'unknown';
}

/**
 * The `md3-toon` command line. `argv` is the arguments after the program name
 * (`process.argv.slice(2)`); returns the exit code (see {@link EXIT_OK}). With `--json`, inspect
 * writes JSON Lines: one document per model, so a pk3 of 60 models gives 60 lines.
 *
 * @example
 * const code = await main(['inspect', 'lower.md3', '--json'], {
 *   stdout: (s) => process.stdout.write(s),
 *   stderr: (s) => process.stderr.write(s),
 * });
 */
export async function main(argv: string[], io: CLIIO): Promise<number> {
  const [command, ...rest] = argv;
  try {
    switch (command) {
      case undefined:
        throw new UsageError('no command given');
      case 'help':
      case '--help':
      case '-h':
        io.stdout(USAGE);
        return EXIT_OK;
      case '--version':
        io.stdout(`${PROGRAM} ${version()}\n`);
        return EXIT_OK;
      case 'inspect':
        return await inspect(rest, io);
      case 'render':
        return await render(rest, io);
      default:
        throw new UsageError(`unknown command "${command}"`);
    }
  } catch (error) {
    if (!(error instanceof UsageError)) throw error;
    io.stderr(`${PROGRAM}: ${error.message} (see ${PROGRAM} --help)\n`);
    return EXIT_USAGE;
  }
}
