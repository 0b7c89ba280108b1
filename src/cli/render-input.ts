/**
 * What `md3-toon render` is pointed at, read and checked before any browser starts: one target
 * ({@link readInput}), or every player (and model) of a pack or game folder ({@link readAll}).
 * Bad input fails with one line, for that item alone.
 */
import { basename } from 'node:path';
import { catalogue } from '../formats/catalogue.js';
import { messageOf } from '../formats/error.js';
import { parseMD3 } from '../formats/md3/read.js';
import { barrelPath } from '../formats/weapon.js';
import {
  budgetOf,
  parseWeapon,
  readSettings,
  SETTINGS,
  type SettingKey,
  settingsFor,
} from '../view/settings.js';
import {
  isArchiveFile,
  isFileSync,
  isFolderSync,
  readInputFile,
  splitTarget,
  UsageError,
  userMessage,
} from './common.js';
import { readPlayer } from './content-input.js';
import { neededFiles, openStack, pickIn, type Stack, type StackPick } from './content-stack.js';
import { fileBody } from './file-pk3.js';
import type { Input, Served } from './render-page.js';
import { servedArchive } from './served-archive.js';

/** The drawing settings the CLI takes, each a flag of the setting's name (and older names). */
export const CLI_SETTINGS = settingsFor('cli');

/** Every settings flag and the setting it sets. */
export const SETTING_FLAGS = new Map<string, SettingKey>(
  CLI_SETTINGS.flatMap((k) => [SETTINGS[k].name, ...SETTINGS[k].flagAliases].map((f) => [f, k])),
);

/** The settings only a player has: a usage error for one .md3. */
const PLAYER_SETTINGS: ReadonlySet<SettingKey> = new Set([
  'skin',
  'legsAnimation',
  'torsoAnimation',
  'time',
  'lod',
  'weapon',
]);
/** The settings that name an animation, checked against the player's animation.cfg. */
const ANIMATION_SETTINGS: ReadonlySet<SettingKey> = new Set(['legsAnimation', 'torsoAnimation']);

/** Flag values as parseArgs gives them. */
export type FlagValues = Record<string, string | boolean | string[] | undefined>;

/** One target read: what to serve, the page's query for it, and what to call its picture. */
export interface ReadInput {
  input: Input;
  query: Record<string, string>;
  /** For a bare pk3 or folder: what was chosen in it. */
  chose?: string;
  problems: readonly string[];
  /** The player's name, or the model's path without `.md3` (a file's base name). */
  name: string;
  /** The files and packs the content came from. */
  sources: readonly string[];
}

/**
 * The files `--weapon` needs (its model, its barrel's, their images), read from the stack and
 * checked here; none without the flag.
 * @throws Error (one line) for a weapon the content does not have; its MD3Error for a broken one
 */
async function weaponFiles(
  stack: Awaited<ReturnType<typeof openStack>>,
  values: FlagValues,
  largeModels: boolean,
): Promise<string[]> {
  const given = values.weapon;
  if (typeof given !== 'string') return [];
  const path = parseWeapon(given);
  if (path === undefined) return [];
  if (!stack.vfs.has(path)) {
    throw new Error(
      `--weapon ${given}: the content has no ${path} (give the pack that holds it with --pak)`,
    );
  }
  parseMD3(await stack.vfs.read(path), { file: path, largeModels });
  const files = await neededFiles(stack, { model: path });
  const barrel = barrelPath(path);
  if (stack.vfs.has(barrel)) files.push(...(await neededFiles(stack, { model: barrel })));
  return files;
}

/** The budget the flags give (checked already by settingsQuery). */
function flagBudget(values: FlagValues) {
  return budgetOf(
    readSettings((name) => (typeof values[name] === 'string' ? values[name] : undefined), {
      face: 'cli',
      warn: () => {},
    }),
  );
}

/**
 * The page's `model` (and `player`) for the argument, the files to serve, and, for a bare pk3
 * or folder, what was chosen in it. One .md3 is served alone; anything else is the stack of
 * `paks` and the target, served as one archive the page picks the model or player from, so a
 * model's shaders find their scripts and images as a player's do: a lone pk3 as it is, a stack
 * or folder as a stored archive of the files the pick needs ({@link neededFiles}).
 */
export async function readInput(
  arg: string,
  values: Record<string, string | boolean | undefined>,
  paks: readonly string[],
  prefix = '/__input',
): Promise<ReadInput> {
  const target = splitTarget(arg, isFileSync, isFolderSync);
  // The budget the flags give (checked already by settingsQuery), for what is read here too.
  const budget = budgetOf(
    readSettings((name) => (typeof values[name] === 'string' ? values[name] : undefined), {
      face: 'cli',
      warn: () => {},
    }),
  );
  const skin = typeof values.skin === 'string' ? values.skin.toLowerCase() : 'default';
  const playerFlags = (what: string) => {
    for (const [flag, key] of SETTING_FLAGS) {
      if (values[flag] !== undefined && PLAYER_SETTINGS.has(key)) {
        throw new UsageError(`render: --${flag} is for players; ${what} is one .md3`);
      }
    }
  };
  if (target.kind === 'file' && isFileSync(target.path) && !(await isArchiveFile(target.path))) {
    if (paks.length > 0) {
      throw new UsageError(`render: --pak stacks packs under a .pk3 or folder; ${arg} is one .md3`);
    }
    playerFlags(arg);
    const bytes = await readInputFile(target.path);
    parseMD3(bytes, { file: arg, largeModels: budget.largeModels });
    return {
      input: new Map([[`${prefix}/model.md3`, async () => bytes]]),
      query: { model: `${prefix}/model.md3` },
      problems: [],
      name: basename(target.path).replace(/\.md3$/i, ''),
      sources: [target.path],
    };
  }
  const base = target.kind === 'file' ? target.path : target.archive;
  const stack = await openStack([...paks, base], budget);
  const pick = pickIn(stack, target.kind === 'member' ? target.member : '');
  const chose = !pick.chosen
    ? undefined
    : 'player' in pick
      ? `rendering models/players/${pick.player} (its first player)`
      : `rendering ${pick.model} (its first model; it has no players)`;
  let weapon: string[] = [];
  if ('model' in pick) {
    playerFlags(pick.model);
    parseMD3(await stack.vfs.read(pick.model), {
      file: pick.model,
      largeModels: budget.largeModels,
    });
  } else {
    weapon = await weaponFiles(stack, values, budget.largeModels);
    const player = await readPlayer(stack, pick.player, skin);
    for (const [flag, key] of SETTING_FLAGS) {
      if (!ANIMATION_SETTINGS.has(key)) continue;
      const name = values[flag];
      if (typeof name === 'string' && player.animation && !(name in player.animation.byName)) {
        throw new Error(
          `--${flag} ${name}: player ${player.player.name} has no such animation; it has ${player.animation.animations.map((a) => a.name).join(', ')}`,
        );
      }
    }
  }
  // A lone pk3 with a player is served as it is (the page reads what it shows by ranges and
  // inflates it natively); else a stored archive of the files it needs, each read when the page
  // asks for it (servedArchive): a model is then the first model the page picks (the page's
  // model= takes no path inside a .pk3 to a .md3); a player is named.
  const bytes =
    stack.single !== undefined && 'player' in pick
      ? stack.single
      : await servedArchive(stack.vfs, servedFiles([weapon, await neededFiles(stack, pick)]));
  const input: Input = new Map([[`${prefix}/archive.pk3`, async () => bytes]]);
  const query: Record<string, string> =
    'model' in pick
      ? { model: `${prefix}/archive.pk3` }
      : { model: `${prefix}/archive.pk3`, player: pick.player };
  const name = 'model' in pick ? pick.model.replace(/\.md3$/, '') : pick.player;
  const sources = stack.sources;
  return { input, query, problems: stack.problems, name, sources, ...(chose ? { chose } : {}) };
}

/** One picture of a content's batch: a player with a skin, or a model. */
export interface PlannedItem {
  /** What it is, for its lines: `sarge`, `sarge (red)`, `models/weapons2/x/x.md3`. */
  label: string;
  /** The picture's path below the output folder, without extension: `sarge`, `sarge_red`. */
  name: string;
  pick: { player: string; skin: string } | { model: string };
  /** Why it cannot be rendered, found here (a part that does not parse); else undefined. */
  failed?: string;
  /** With `files`: the content's files it is drawn from (models, skins, scripts, images). */
  files?: string[];
}

/** A content's every player (and model), read once and served as one archive. */
export interface ReadAll {
  input: Input;
  /** The page's query that loads the content (its first good player shown). */
  query: Record<string, string>;
  items: PlannedItem[];
  problems: readonly string[];
  sources: readonly string[];
}

/** The files of an archive served for pictures: each once, in name order. */
function servedFiles(lists: readonly (readonly string[])[]): string[] {
  return [...new Set(lists.flat())].sort();
}

/** What {@link readAll} is asked for. */
export interface ReadAllOptions {
  skins: 'default' | 'all';
  models: boolean;
  prefix: string;
  files?: boolean;
}

/**
 * A content's pictures planned and checked, before anything is served: plain data, so that a
 * worker thread can make it ({@link planAll}) while the main thread starts the browser.
 */
export interface PlannedAll extends Omit<ReadAll, 'input'> {
  /** What the page is served: the lone pack as it is, or an archive of these files. */
  serve: { pack: string } | { files: string[] };
}

/**
 * Every player of the pack or game folder `arg` (over `paks`) with its default skin (`skins`
 * 'all': each skin), and with `models` every other model too; each checked here, a failure kept
 * on its item. The content is served once: a lone pk3 as it is, else an archive of what the
 * items need.
 * @throws Error (one line) when the content itself cannot be read; UsageError for a member path
 */
export async function readAll(
  arg: string,
  values: FlagValues,
  paks: readonly string[],
  options: ReadAllOptions,
): Promise<ReadAll> {
  const { plan, stack } = await planWith(arg, values, paks, options);
  return served(plan, stack, options.prefix);
}

/**
 * {@link readAll}'s plan alone: its checks, what each picture needs, and what to serve.
 * @throws what readAll throws
 */
export async function planAll(
  arg: string,
  values: FlagValues,
  paks: readonly string[],
  options: ReadAllOptions,
): Promise<PlannedAll> {
  return (await planWith(arg, values, paks, options)).plan;
}

/**
 * The ReadAll of a plan made elsewhere ({@link planAll}, on a worker thread): what it serves,
 * the content mounted again here for an archive of its files (directories read, nothing else).
 */
export async function servePlan(
  plan: PlannedAll,
  arg: string,
  values: FlagValues,
  paks: readonly string[],
  prefix: string,
): Promise<ReadAll> {
  if ('pack' in plan.serve) return served(plan, undefined, prefix);
  const target = splitTarget(arg, isFileSync, isFolderSync);
  const base = target.kind === 'member' ? target.archive : target.path;
  const stack = await openStack([...paks, base], flagBudget(values));
  return served(plan, stack, prefix);
}

/** A plan and what it serves, at `prefix`. */
async function served(
  plan: PlannedAll,
  stack: Stack | undefined,
  prefix: string,
): Promise<ReadAll> {
  const { serve, ...rest } = plan;
  // As for one picture (readInput): a lone pk3 as it is, read by ranges and inflated by the
  // page; else a stored archive of what the pictures need, each file read when the page asks.
  const archive: Served =
    'pack' in serve
      ? (stack?.single ?? (await fileBody(serve.pack)))
      : await servedArchive((stack as Stack).vfs, serve.files);
  return { ...rest, input: new Map([[`${prefix}/archive.pk3`, async () => archive]]) };
}

async function planWith(
  arg: string,
  values: FlagValues,
  paks: readonly string[],
  options: ReadAllOptions,
): Promise<{ plan: PlannedAll; stack: Stack }> {
  const target = splitTarget(arg, isFileSync, isFolderSync);
  if (target.kind === 'member') {
    throw new UsageError(`render: --all renders a whole .pk3 or game folder, not ${arg}`);
  }
  if (isFileSync(target.path) && !(await isArchiveFile(target.path))) {
    throw new UsageError(`render: --all renders a whole .pk3 or game folder; ${arg} is one .md3`);
  }
  const budget = flagBudget(values);
  const stack = await openStack([...paks, target.path], budget);
  const found = catalogue(stack.vfs);
  // Every player holds it: a weapon the content lacks fails the whole content, at once.
  const weapon =
    found.players.length > 0 ? await weaponFiles(stack, values, budget.largeModels) : [];
  const items: PlannedItem[] = [];
  const good: StackPick[] = [];
  /** The files each good pick needs, found once (neededFiles). */
  const needed = new Map<StackPick, string[]>();
  /**
   * A pick checked good: its files found when the report or the archive served needs them
   * (a lone pk3 is served as it is); returns them for the report.
   */
  const keep = async (pick: StackPick): Promise<string[] | undefined> => {
    if (options.files || stack.single === undefined) {
      needed.set(pick, await neededFiles(stack, pick));
    }
    good.push(pick);
    return options.files ? needed.get(pick) : undefined;
  };
  const players = stack.folderPlayer
    ? found.players.filter((p) => p.name === stack.folderPlayer)
    : found.players;
  for (const player of players) {
    const names = player.skins.map((s) => s.name);
    const skins =
      options.skins === 'all' && names.length > 0
        ? names
        : [names.includes('default') || names.length === 0 ? 'default' : names[0]];
    // Checked once for all its skins (each is one it has, or the skinless player's default).
    let failed: string | undefined;
    let files: string[] | undefined;
    try {
      await readPlayer(stack, player.name, undefined);
      files = await keep({ player: player.name });
    } catch (error) {
      failed = userMessage(error) ?? messageOf(error);
    }
    for (const skin of skins) {
      items.push({
        label: skin === 'default' ? player.name : `${player.name} (${skin})`,
        name: options.skins === 'all' && names.length > 0 ? `${player.name}_${skin}` : player.name,
        pick: { player: player.name, skin },
        ...(failed !== undefined ? { failed } : {}),
        ...(files ? { files } : {}),
      });
    }
  }
  if (options.models) {
    for (const model of found.models) {
      const item: PlannedItem = {
        label: model.path,
        name: model.path.replace(/\.md3$/, ''),
        pick: { model: model.path },
      };
      try {
        // Each model one load, as the page loads it.
        parseMD3(await stack.vfs.forLoad().read(model.path), {
          file: model.path,
          largeModels: budget.largeModels,
        });
        const files = await keep({ model: model.path });
        if (files) item.files = files;
      } catch (error) {
        item.failed = userMessage(error) ?? messageOf(error);
      }
      items.push(item);
    }
  }
  if (items.length === 0) {
    throw new Error(
      options.models ? 'no MD3 models in it' : 'no players in it (--models renders its models)',
    );
  }
  const serve: PlannedAll['serve'] =
    stack.single !== undefined
      ? { pack: target.path }
      : { files: servedFiles([weapon, ...good.map((pick) => needed.get(pick) ?? [])]) };
  const path = `${options.prefix}/archive.pk3`;
  const first = good.find((p) => 'player' in p);
  const plan: PlannedAll = {
    query: { model: path, ...(first && 'player' in first ? { player: first.player } : {}) },
    items,
    problems: stack.problems,
    sources: stack.sources,
    serve,
  };
  return { plan, stack };
}
