/**
 * What `md3-toon render` and `inspect` are pointed at when it is a player, not one .md3:
 * `archive.pk3:models/players/NAME` or a `models/players/NAME/` folder on disk. Checked here
 * with the format library (the player exists, has the skin, its parts parse), so bad input
 * fails with one line before any browser starts.
 */
import { readdir, stat } from 'node:fs/promises';
import { join, relative, resolve, sep } from 'node:path';
import { type AnimationConfig, parseAnimationCfg } from '../formats/animation-cfg.js';
import { type BudgetLimits, ContentBudget } from '../formats/budget.js';
import { catalogue, PLAYER_PARTS, type PlayerModel } from '../formats/catalogue.js';
import { parseMD3 } from '../formats/md3/read.js';
import type { MD3Model } from '../formats/md3/types.js';
import { folderMount } from '../formats/mount.js';
import { VirtualFS } from '../formats/vfs.js';
import { readInputFile } from './common.js';

/** A player folder's files, as URL paths below the server's `/__input/` and their disk paths. */
export interface FolderFiles {
  /** The folder as the game sees it, e.g. `models/players/sergei/`. */
  mount: string;
  /** Path relative to the mount -> file on disk. */
  files: Map<string, string>;
}

export interface PlayerInput {
  vfs: VirtualFS;
  player: PlayerModel;
  /** Parsed parts, for the summary and checks. */
  models: { lower: MD3Model; upper: MD3Model; head: MD3Model };
  animation: AnimationConfig | undefined;
  /** For a pk3: its bytes; for a folder: its files. */
  archive?: Uint8Array;
  folder?: FolderFiles;
}

/** Up to this many files are taken from a folder (a player has a few dozen). */
const MAX_FOLDER_FILES = 2000;

/** Reads a folder's files (recursively) as the mount of a player folder. */
export async function readFolder(path: string): Promise<FolderFiles> {
  const root = resolve(path);
  const files = new Map<string, string>();
  const walk = async (dir: string): Promise<void> => {
    for (const entry of await readdir(dir, { withFileTypes: true })) {
      const full = join(dir, entry.name);
      if (entry.isDirectory()) await walk(full);
      else if (entry.isFile()) {
        if (files.size >= MAX_FOLDER_FILES) {
          throw new Error(`more than ${MAX_FOLDER_FILES} files: not a player folder`);
        }
        files.set(relative(root, full).split(sep).join('/'), full);
      }
    }
  };
  await walk(root);
  return { mount: folderMount(root), files };
}

/**
 * A player from `archive.pk3` + `member` (`models/players/NAME`, with or without the trailing
 * slash) or from a folder on disk.
 *
 * @throws Error with a one-line message naming what is missing.
 */
export async function readPlayerInput(
  source: { archive: string; member: string } | { folder: string },
  skin: string,
  budget?: Partial<BudgetLimits>,
): Promise<PlayerInput> {
  const vfs = new VirtualFS({ budget: new ContentBudget(budget) });
  let archive: Uint8Array | undefined;
  let folder: FolderFiles | undefined;
  let name: string;
  if ('archive' in source) {
    archive = await readInputFile(source.archive);
    vfs.addPK3(archive, source.archive);
    name = source.member.replace(/\\/g, '/').replace(/\/+$/, '').split('/').pop() ?? '';
  } else {
    if (!(await stat(source.folder)).isDirectory()) throw new Error('not a folder');
    folder = await readFolder(source.folder);
    const mount = folder.mount;
    await vfs.addFiles(
      [...folder.files].map(([path, file]) => ({
        path: mount + path,
        read: () => readInputFile(file),
      })),
    );
    name = mount.replace(/\/$/, '').split('/').pop() ?? '';
  }
  const { players } = catalogue(vfs);
  const player = players.find((p) => p.name === name.toLowerCase());
  if (!player) {
    throw new Error(
      `no player "${name}" (models/players/NAME/ with lower, upper and head.md3)${players.length ? `; there are ${players.map((p) => p.name).join(', ')}` : ''}`,
    );
  }
  if (!player.skins.some((s) => s.name === skin)) {
    throw new Error(
      `player ${player.name} has no skin "${skin}": ${player.skins.map((s) => s.name).join(', ') || 'none'}`,
    );
  }
  const read = async (path: string) =>
    parseMD3(await vfs.read(path), { file: path, largeModels: vfs.budget.limits.largeModels });
  const [lower, upper, head] = await Promise.all(
    PLAYER_PARTS.map((part) => read(player.parts[part].path)),
  );
  const animation = player.animationCfg
    ? parseAnimationCfg(await vfs.readText(player.animationCfg), player.animationCfg)
    : undefined;
  return {
    vfs,
    player,
    models: { lower, upper, head },
    animation,
    ...(archive ? { archive } : {}),
    ...(folder ? { folder } : {}),
  };
}
