/**
 * Content as users keep it, for `render` and `inspect`: pk3 files, game folders (baseq3/,
 * baseoa/, a mod folder) and player folders, stacked in the order given (later ones override
 * earlier ones), and what the page is given to show one player or model of it.
 */
import { readdir, stat } from 'node:fs/promises';
import { basename, join, relative, resolve, sep } from 'node:path';
import { type BudgetLimits, ContentBudget } from '../formats/budget.js';
import { catalogue, defaultPick } from '../formats/catalogue.js';
import { MD3ToonError, messageOf } from '../formats/error.js';
import { parseMD3 } from '../formats/md3/read.js';
import type { MD3Model } from '../formats/md3/types.js';
import { folderMount } from '../formats/mount.js';
import { normalizeQ3Path } from '../formats/shader-path.js';
import {
  buildShaderLibrary,
  type ShaderFile,
  type ShaderLibrary,
} from '../formats/shader-script.js';
import { parseSkin } from '../formats/skin.js';
import { comparePaths, findImage, type VFSFile, VirtualFS } from '../formats/vfs.js';
import { InputFileError, readInputFile, userMessage } from './common.js';
import { type FileBody, mountFilePK3 } from './file-pk3.js';

/** A player by name, or a model by its game path. */
export type StackPick = { player: string } | { model: string };

/** Content mounted from the command line. */
export interface Stack {
  vfs: VirtualFS;
  /** What was mounted, lowest priority first, as {@link VirtualFS.sourceOf} reports it. */
  sources: string[];
  /** The one pk3 the stack is, when it is exactly one: its file, to serve by ranges. */
  single?: FileBody;
  /** Packs of a game folder that did not open and were left out, one line each. */
  problems: string[];
  /** The player a bare player folder (`…/models/players/NAME`) names. */
  folderPlayer?: string;
}

/** A folder's entries as files and folders, symbolic links followed (a dangling one left out). */
async function entries(dir: string): Promise<{ name: string; isFile: boolean; isDir: boolean }[]> {
  const list = await readdir(dir, { withFileTypes: true });
  const out = await Promise.all(
    list.map(async (e) => {
      if (!e.isSymbolicLink()) return { name: e.name, isFile: e.isFile(), isDir: e.isDirectory() };
      const target = await stat(join(dir, e.name)).catch(() => undefined);
      return { name: e.name, isFile: !!target?.isFile(), isDir: !!target?.isDirectory() };
    }),
  );
  return out.sort((a, b) => comparePaths(a.name, b.name));
}

/** Up to this many loose files are taken from a game folder (a player folder: 2000). */
const MAX_FOLDER_FILES = 50_000;
const MAX_PLAYER_FOLDER_FILES = 2000;
/** Folders nested deeper than this are not entered (a symbolic link to a folder above, say). */
const MAX_FOLDER_DEPTH = 32;

/** Folders whose presence makes a folder a game folder. */
const GAME_SUBFOLDERS = new Set(['models', 'scripts', 'textures']);

/**
 * A game folder holds a `.pk3` file, a `.pk3dir` folder or a `models/`, `scripts/` or
 * `textures/` folder; any other folder is a player folder (its lower.md3, upper.md3, head.md3
 * and skins).
 */
export async function isGameFolder(path: string): Promise<boolean> {
  return (await entries(path)).some(
    (e) =>
      (e.isFile && /\.pk3$/i.test(e.name)) ||
      (e.isDir && (/\.pk3dir$/i.test(e.name) || GAME_SUBFOLDERS.has(e.name.toLowerCase()))),
  );
}

/** Every file below `dir`, as game paths (relative, "/") and disk paths. */
async function walk(
  dir: string,
  skip: (rel: string, isDir: boolean) => boolean,
  max = MAX_FOLDER_FILES,
) {
  const root = resolve(dir);
  const files: { path: string; file: string }[] = [];
  const visit = async (at: string, depth: number): Promise<void> => {
    for (const entry of await entries(at)) {
      const full = join(at, entry.name);
      const rel = relative(root, full).split(sep).join('/');
      if (entry.isDir) {
        if (!skip(rel, true) && depth < MAX_FOLDER_DEPTH) await visit(full, depth + 1);
      } else if (entry.isFile && !skip(rel, false)) {
        if (files.length >= max) {
          throw new Error(`more than ${max} files in ${dir}: not a player or game folder`);
        }
        files.push({ path: rel, file: full });
      }
    }
  };
  await visit(root, 0);
  return files;
}

const asLoose = (files: { path: string; file: string }[], mount = ''): VFSFile[] =>
  files.map(({ path, file }) => ({ path: mount + path, read: () => readInputFile(file) }));

/** A `.pk3` inside a folder is no loose file, nor a `.pk3dir` below the top: left out. */
const notContent = (rel: string, isDir: boolean) =>
  isDir ? /\.pk3dir$/i.test(rel) : /\.pk3$/i.test(rel);

/**
 * Mounts one command-line source over what `vfs` holds: a pk3 file; a `.pk3dir` folder (its
 * files at the root); a game folder as ioquake3's FS_AddGameDirectory does (its .pk3 files and
 * .pk3dir folders in FS_PathCmp name order, each over the ones before, then its loose files over
 * all of them); else a player folder, mounted where its path says ({@link folderMount}).
 * Returns the labels mounted, lowest first, and for a lone pk3 its file, to serve by ranges.
 */
export async function mountSource(
  vfs: VirtualFS,
  path: string,
): Promise<{ labels: string[]; file?: FileBody; player?: string; problems?: string[] }> {
  const info = await stat(path);
  if (!info.isDirectory()) {
    const file = await mountFilePK3(vfs, path);
    return { labels: [path], file };
  }
  if (/\.pk3dir$/i.test(basename(resolve(path)))) {
    await vfs.addFiles(asLoose(await walk(path, notContent)), path);
    return { labels: [path] };
  }
  if (!(await isGameFolder(path))) {
    const mount = folderMount(resolve(path));
    const files = await walk(path, notContent, MAX_PLAYER_FOLDER_FILES);
    await vfs.addFiles(asLoose(files, mount), path);
    return { labels: [path], player: mount.split('/').filter(Boolean).pop() ?? '' };
  }
  const packs = (await entries(path)).filter(
    (e) => (e.isFile && /\.pk3$/i.test(e.name)) || (e.isDir && /\.pk3dir$/i.test(e.name)),
  );
  const labels: string[] = [];
  const problems: string[] = [];
  for (const pack of packs) {
    const at = join(path, pack.name);
    if (!pack.isFile) await vfs.addFiles(asLoose(await walk(at, notContent)), at);
    else {
      try {
        await mountFilePK3(vfs, at);
      } catch (error) {
        // As the engine does, a pack that does not open is left out and the others stay.
        const message = userMessage(error);
        if (message === undefined) throw error;
        problems.push(`${at}: left out: ${message}`);
        continue;
      }
    }
    labels.push(at);
  }
  const loose = join(path, '/');
  await vfs.addFiles(asLoose(await walk(path, notContent)), loose);
  labels.push(loose);
  return { labels, problems };
}

/** The sources mounted in order, each over the ones before. */
export async function openStack(paths: readonly string[], budget?: Partial<BudgetLimits>) {
  const vfs = new VirtualFS({ budget: new ContentBudget(budget) });
  const stack: Stack = { vfs, sources: [], problems: [] };
  for (const [i, path] of paths.entries()) {
    const mounted = await mountSource(vfs, path).catch((error: unknown) => {
      // The target's own failure is said under its name; a --pak's names the --pak.
      if (i === paths.length - 1) throw error;
      throw new InputFileError(`--pak ${path}: ${userMessage(error) ?? messageOf(error)}`);
    });
    stack.sources.push(...mounted.labels);
    stack.problems.push(...(mounted.problems ?? []));
    if (i === paths.length - 1 && mounted.player !== undefined) {
      stack.folderPlayer = mounted.player;
    }
    if (paths.length === 1 && mounted.file) stack.single = mounted.file;
  }
  return stack;
}

/**
 * What `member` names in the stack: a `.md3` path, a player (`models/players/NAME` or `NAME`),
 * or, for '', the player a player folder is, else the first player, else the first model.
 * @throws Error naming what is missing
 */
export function pickIn(stack: Stack, member: string): StackPick & { chosen: boolean } {
  const wanted = normalizeQ3Path(member.trim()).replace(/\/+$/, '');
  if (wanted === '') {
    if (stack.folderPlayer !== undefined) return { player: stack.folderPlayer, chosen: false };
    const pick = defaultPick(catalogue(stack.vfs));
    if (pick === undefined) throw new Error('no MD3 models in it');
    return { ...pick, chosen: true };
  }
  if (wanted.endsWith('.md3')) {
    if (!stack.vfs.has(wanted)) throw new Error(`no file "${wanted}" in it`);
    return { model: wanted, chosen: false };
  }
  return { player: wanted.split('/').pop() ?? '', chosen: false };
}

/** True for a stage image that is no file: $whiteimage, $lightmap, "*" internal images. */
const builtin = (map: string) => map.startsWith('$') || map.startsWith('*');

/** What {@link neededFiles} has read of each stack: a batch asks for every player's files. */
const seen = new WeakMap<
  Stack,
  { library?: Promise<ShaderLibrary>; shaders: Map<string, Promise<string[]>> }
>();

function seenOf(stack: Stack) {
  let found = seen.get(stack);
  if (!found) {
    found = { shaders: new Map() };
    seen.set(stack, found);
  }
  return found;
}

/** The shader names a model's surfaces give. */
function shaderNames(model: MD3Model): string[] {
  return model.surfaces.flatMap((s) => s.shaders.map((sh) => sh.name));
}

/**
 * Keeps the shader names of the stack's model at `path`, parsed already (a player's parts, when
 * it was checked), so that {@link neededFiles} does not read and parse it again.
 */
export function noteModel(stack: Stack, path: string, model: MD3Model): void {
  const cache = seenOf(stack).shaders;
  if (!cache.has(path)) cache.set(path, Promise.resolve(shaderNames(model)));
}

/**
 * The shader names of the model at `path` (none for one that does not parse), read once, through
 * `vfs` (a load's view of the stack's).
 */
function modelShaders(stack: Stack, vfs: VirtualFS, path: string): Promise<string[]> {
  const cache = seenOf(stack).shaders;
  let names = cache.get(path);
  if (!names) {
    names = (async () => {
      try {
        return shaderNames(parseMD3(await vfs.read(path), { file: path, largeModels: true }));
      } catch (error) {
        if (error instanceof MD3ToonError) return [];
        throw error;
      }
    })();
    cache.set(path, names);
  }
  return names;
}

/** The stack's shader scripts as one library (a script that cannot be read left out), once. */
function scriptLibrary(stack: Stack, scripts: readonly string[]): Promise<ShaderLibrary> {
  const cache = seenOf(stack);
  cache.library ??= (async () => {
    const texts: ShaderFile[] = [];
    for (const path of scripts) {
      try {
        texts.push({ path, text: await stack.vfs.readText(path) });
      } catch (error) {
        if (!(error instanceof MD3ToonError)) throw error;
      }
    }
    return buildShaderLibrary(texts);
  })();
  return cache.library;
}

/**
 * The files the page needs to show `pick` from the stack: every shader script, the player's
 * folder (or the model and its LODs), and each image its models' and skins' shader names
 * resolve to, directly or through a script's stages. A big game folder is not copied whole.
 */
export async function neededFiles(stack: Stack, pick: StackPick): Promise<string[]> {
  // One load's reads: what a pick inflates is counted on its own (ContentBudget.forLoad).
  const vfs = stack.vfs.forLoad();
  const files = new Set<string>();
  const scripts = vfs.list('scripts/').filter((p) => p.endsWith('.shader'));
  for (const p of scripts) files.add(p);
  const names: string[] = [];
  let models: string[];
  if ('player' in pick) {
    const folder = `models/players/${pick.player}/`;
    const inFolder = vfs.list(folder);
    for (const p of inFolder) files.add(p);
    models = inFolder.filter((p) => p.endsWith('.md3'));
    for (const p of inFolder.filter((f) => f.endsWith('.skin'))) {
      try {
        for (const shader of parseSkin(await vfs.readText(p), p).surfaces.values()) {
          names.push(shader);
        }
      } catch (error) {
        if (!(error instanceof MD3ToonError)) throw error;
      }
    }
  } else {
    const stem = pick.model.replace(/\.md3$/, '');
    models = vfs
      .list(stem)
      .filter((p) => p === pick.model || /^_[1-9][0-9]*\.md3$/.test(p.slice(stem.length)));
    for (const p of models) files.add(p);
  }
  for (const p of models) names.push(...(await modelShaders(stack, vfs, p)));
  const library = await scriptLibrary(stack, scripts);
  const addImage = (name: string) => {
    const image = findImage(vfs, name);
    if (image !== undefined) files.add(image);
  };
  for (const name of names) {
    addImage(name);
    for (const stage of library.get(name)?.stages ?? []) {
      for (const map of [stage.map, ...(stage.animMap?.maps ?? [])]) {
        if (map !== undefined && !builtin(map)) addImage(map);
      }
    }
  }
  return [...files].sort();
}
