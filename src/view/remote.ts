/**
 * Content from URLs, for the page's `model=` and the `<md3-viewer>` element's `src`: one
 * `.md3`, a `.pk3` (optionally `#path/in/archive`), or a player folder ending in `/`, fetched
 * with byte progress and mounted in a VirtualFS as the game would see it.
 *
 * A folder URL that answers with a JSON array of file names is mounted as listed (each file
 * fetched when read). Any other folder (a plain static server) is read the way the engine
 * loads a player: `lower.md3`, `upper.md3`, `head.md3`, `animation.cfg`, the skin's three
 * `.skin` files, then every image the skins and the models name, looked for from the game
 * folder above the URL's `models/` (and beside the model when the URL has none).
 */
import { type BudgetLimits, ContentBudget } from '../formats/budget.js';
import { defaultPick, PLAYER_PARTS, resolveSurfaceShader } from '../formats/catalogue.js';
import { MD3ToonError } from '../formats/error.js';
import { below, gameRoot, imageFiles } from '../formats/game-url.js';
import { parseMD3 } from '../formats/md3/read.js';
import type { MD3Model } from '../formats/md3/types.js';
import { folderMount } from '../formats/mount.js';
import { normalizeQ3Path } from '../formats/shader-path.js';
import { parseSkin, type Skin } from '../formats/skin.js';
import { type VFSFile, VirtualFS } from '../formats/vfs.js';
import { decodeLatin1 } from '../formats/zip.js';
import { ContentCache } from '../three/content.js';
import { type ByteProgress, fetchBytes, Progress, RemoteError } from './http.js';
import { mountRemotePK3, type RangedPK3 } from './ranged-pk3.js';
import type { Source } from './stage.js';

export {
  fetchBytes,
  RemoteError,
  type RemoteErrorCode,
  type RemoteErrorOptions,
} from './http.js';

export interface RemoteOptions {
  /** What relative URLs are relative to (default: the document's URL). */
  base?: string;
  /** The player skin variant a folder URL reads (default `default`). */
  skin?: string;
  signal?: AbortSignal;
  /**
   * Called with the fraction of the bytes read so far, 0..1, never decreasing, and the bytes
   * read and expected so far over every request (more requests may follow until the fraction
   * is 1).
   */
  onProgress?: (fraction: number, bytes: ByteProgress) => void;
  /** Fetches (default: the global fetch). */
  fetch?: typeof fetch;
  /**
   * A folder URL: `first` asks the folder for a JSON listing before anything else (a server made
   * for it); `fallback` (default) reads the player's files by name and asks for a listing only
   * when there is no lower.md3 (so a plain static server sees no request that fails).
   */
  listing?: 'first' | 'fallback';
  /**
   * What the content may cost (defaults: {@link BUDGET_DEFAULTS}): every byte downloaded for it
   * counts against `download`, and the content's VirtualFS and ContentCache keep counting.
   */
  budget?: Partial<BudgetLimits>;
  /**
   * A `.pk3` URL: `true` (default) reads it by HTTP ranges where the server allows them (its
   * directory, then only the files read); `false` reads it whole.
   */
  ranges?: boolean;
  /**
   * A `.pk3` read by ranges: the part after `#` whose files to fetch ahead (default: the URL's
   * own), for a caller that picks in the archive later.
   */
  readAhead?: string;
}

/** What a URL gave: a source for {@link Stage.show}, and the player or model it names. */
export interface RemoteContent {
  source: Extract<Source, { kind: 'content' }>;
  /** The single model's parsed file, for a `.md3` URL. */
  model?: MD3Model;
}

/**
 * `src` resolved against `base` (default: the document's URL), and the part after `#`, decoded.
 * @throws RemoteError `BAD_URL` for a string that is no URL
 */
export function splitSource(src: string, base?: string): { url: URL; inside: string } {
  const hash = src.indexOf('#');
  const path = hash >= 0 ? src.slice(0, hash) : src;
  const inside = hash >= 0 ? decodeSource(src, src.slice(hash + 1)) : '';
  try {
    return { url: new URL(path, base ?? globalThis.location?.href), inside };
  } catch {
    throw new RemoteError('BAD_URL', 'not a URL', { file: src });
  }
}

/**
 * `text` (a part of `src`) with its %-escapes decoded.
 * @throws RemoteError `BAD_URL` for a malformed escape (a lone `%`), naming `src`
 */
function decodeSource(src: string, text: string): string {
  try {
    return decodeURIComponent(text);
  } catch {
    throw new RemoteError('BAD_URL', `malformed %-escape in ${JSON.stringify(text)}`, {
      file: src,
    });
  }
}

/**
 * Reads what `src` names and mounts it, ready to show:
 * - `x.md3`: that model with the textures its shaders name;
 * - `x.pk3`: its first player (else its first model); `x.pk3#models/players/sergei/` that
 *   player, `x.pk3#sergei` likewise, `x.pk3#models/weapons2/shotgun/shotgun.md3` that model;
 * - `folder/`: the player in it.
 *
 * @throws RemoteError (HTTP, BAD_URL, NOT_FOUND); PK3Error, MD3Error and the other format
 *   errors for content that does not parse
 */
export async function loadFromURL(
  src: string,
  options: RemoteOptions = {},
): Promise<RemoteContent> {
  const { url, inside } = splitSource(src, options.base);
  const pathname = decodeSource(src, url.pathname);
  const progress = new Progress(options.onProgress);
  const budget = new ContentBudget(options.budget);
  const get = (u: string) =>
    fetchBytes(u, {
      ...(options.signal ? { signal: options.signal } : {}),
      ...(options.fetch ? { fetch: options.fetch } : {}),
      onBytes: progress.track(u),
      budget,
    });
  let result: RemoteContent;
  if (/\.pk3$/i.test(pathname)) {
    const vfs = new VirtualFS({ budget });
    const ranged = await mountRemotePK3(
      vfs,
      url.href,
      pathname.slice(pathname.lastIndexOf('/') + 1),
      {
        ...(options.signal ? { signal: options.signal } : {}),
        ...(options.fetch ? { fetch: options.fetch } : {}),
        ...(options.ranges === undefined ? {} : { ranges: options.ranges }),
        budget,
        track: (key) => progress.track(key),
      },
      () => get(url.href),
    );
    const source = pickInArchive(new ContentCache(vfs), src, inside);
    if (ranged) await fetchAhead(ranged, source, src, options.readAhead, options.skin ?? 'default');
    result = { source };
  } else if (/\.md3$/i.test(pathname)) {
    result = await md3FromURL(url, pathname, get, budget);
  } else if (pathname.endsWith('/')) {
    result = { source: await folderFromURL(url, pathname, get, options, budget) };
  } else {
    throw new RemoteError('BAD_URL', 'expected a .md3, a .pk3 or a folder ending in /', {
      file: src,
    });
  }
  progress.finish();
  return result;
}

/**
 * Fetches ahead, from an archive read by ranges, what showing a pick reads: its models, skin,
 * animation.cfg and the shader scripts, then the images they name (found as the loader finds
 * them). For `other`, the part after `#` that a caller will pick instead (when the archive has
 * it). Faults are left for the loader to report.
 */
async function fetchAhead(
  ranged: RangedPK3,
  source: RemoteContent['source'],
  src: string,
  other: string | undefined,
  skinName: string,
): Promise<void> {
  let pick = source;
  if (other !== undefined) {
    try {
      pick = pickInArchive(source.content, src, other);
    } catch (error) {
      if (!(error instanceof RemoteError)) throw error;
    }
  }
  const { content } = pick;
  const vfs = content.vfs;
  const scripts = vfs.list('scripts/').filter((p) => p.endsWith('.shader'));
  const parts: { model: string; skin?: string | undefined }[] = [];
  const files: string[] = [];
  if (pick.player !== undefined) {
    const info = content.catalogue().players.find((p) => p.name === pick.player);
    if (info === undefined) return;
    const variant = info.skins.find((s) => s.name === skinName);
    for (const part of PLAYER_PARTS) {
      parts.push({ model: info.parts[part].path, skin: variant?.files[part] });
    }
    if (info.animationCfg !== undefined) files.push(info.animationCfg);
  } else if (pick.model !== undefined) {
    parts.push({ model: pick.model });
  }
  await ranged.prefetch([
    ...parts.flatMap((p) => (p.skin === undefined ? [p.model] : [p.model, p.skin])),
    ...files,
    ...scripts,
  ]);
  const images = await Promise.all(
    parts.map(async (part) => {
      try {
        const model = parseMD3(await vfs.read(part.model), { file: part.model });
        const skin =
          part.skin === undefined ? undefined : parseSkin(await vfs.readText(part.skin), part.skin);
        return await content.imagePaths(model.surfaces, skin);
      } catch (error) {
        if (!(error instanceof MD3ToonError)) throw error;
        return [];
      }
    }),
  );
  await ranged.prefetch(images.flat());
}

/**
 * The player or model `inside` (the part of `src` after `#`) names in an archive's content, or
 * its first player, or its first model: a source for {@link Stage.show} labelled `src`.
 * @throws RemoteError `NOT_FOUND`
 */
export function pickInArchive(
  content: ContentCache,
  src: string,
  inside: string,
): RemoteContent['source'] {
  const vfs = content.vfs;
  const label = src;
  const wanted = normalizeQ3Path(inside.trim());
  if (wanted.endsWith('.md3')) {
    if (!vfs.has(wanted)) throw new RemoteError('NOT_FOUND', `no ${wanted} in it`, { file: src });
    return { kind: 'content', content, label, model: wanted };
  }
  if (wanted !== '') {
    const parts = wanted.split('/').filter(Boolean);
    const player = parts[parts.length - 1];
    if (!vfs.has(`models/players/${player}/lower.md3`)) {
      throw new RemoteError('NOT_FOUND', `no player ${player} in it`, { file: src });
    }
    return { kind: 'content', content, label, player };
  }
  const pick = defaultPick(content.catalogue());
  if (pick === undefined) throw new RemoteError('NOT_FOUND', 'no MD3 models in it', { file: src });
  return { kind: 'content', content, label, ...pick };
}

type Get = (url: string) => Promise<Uint8Array>;

/**
 * Fetches the image each shader name is found as (its own extension, then the others the
 * engine tries), from the game folder or else beside `folder`, and returns them as VFS files
 * at the names' paths. An image found nowhere is left out (the surface shows its fallback).
 */
async function fetchImages(
  names: Iterable<string>,
  root: URL | undefined,
  folder: URL,
  get: Get,
): Promise<VFSFile[]> {
  const unique = new Map<string, { path: string; url: string }[]>();
  for (const name of names) {
    const requests: { path: string; url: string }[] = [];
    for (const file of imageFiles(name)) {
      const url = root ? below(root, file) : below(folder, file.slice(file.lastIndexOf('/') + 1));
      if (url === undefined) break;
      requests.push({ path: normalizeQ3Path(file), url });
    }
    if (requests.length > 0) unique.set(normalizeQ3Path(name), requests);
  }
  const found = await Promise.all(
    [...unique.values()].map(async (requests) => {
      for (const { path, url } of requests) {
        try {
          return { path, bytes: await get(url) };
        } catch (error) {
          // An image that cannot be had is left out (the surface shows its fallback, and the
          // loader says so); only an abort stops the load.
          if (!(error instanceof RemoteError)) throw error;
          if (!error.missing) return undefined;
        }
      }
      return undefined;
    }),
  );
  return found.filter((f): f is { path: string; bytes: Uint8Array } => f !== undefined);
}

async function md3FromURL(
  url: URL,
  pathname: string,
  get: Get,
  budget: ContentBudget,
): Promise<RemoteContent> {
  const bytes = await get(url.href);
  budget.checkFile(bytes.length, url.href);
  const model = parseMD3(bytes, { file: pathname, largeModels: budget.limits.largeModels });
  const root = gameRoot(url, pathname);
  const slash = pathname.lastIndexOf('/');
  // Mounted where the game has it: from the URL's models/ on, else as its folder's.
  const at = root
    ? normalizeQ3Path(pathname.slice(pathname.toLowerCase().lastIndexOf('/models/')))
    : normalizeQ3Path(`${folderMount(pathname.slice(0, slash + 1))}${pathname.slice(slash + 1)}`);
  const shaderNames = model.surfaces.flatMap((s) => s.shaders.map((sh) => sh.name));
  const images = await fetchImages(shaderNames, root, new URL('./', url), get);
  const vfs = new VirtualFS({ budget });
  await vfs.addFiles([{ path: at, bytes }, ...images], url.href);
  return {
    source: { kind: 'content', content: new ContentCache(vfs), label: url.href, model: at },
    model,
  };
}

/** The skin variants looked for in a plain folder that has none of the one asked for. */
const COMMON_SKINS: readonly string[] = ['default', 'red', 'blue'];

/**
 * A player folder's files by the names the engine loads: the three parts, the skin's .skin
 * files, animation.cfg, and every image the skins and models name.
 */
async function playerFiles(
  url: URL,
  pathname: string,
  mount: string,
  get: Get,
  options: RemoteOptions,
  budget: ContentBudget,
): Promise<VFSFile[]> {
  const skin = options.skin ?? 'default';
  const names = [
    ...PLAYER_PARTS.map((p) => `${p}.md3`),
    ...PLAYER_PARTS.map((p) => `${p}_${skin}.skin`),
    'animation.cfg',
  ];
  // lower.md3 first: a folder without it is no player, and says so before other requests.
  const lower = { path: `${mount}lower.md3`, bytes: await get(new URL('lower.md3', url).href) };
  const files = await Promise.all(
    names.slice(1).map(async (name) => {
      try {
        return { path: mount + name, bytes: await get(new URL(name, url).href) };
      } catch (error) {
        // Only the models must be there: a missing skin or animation.cfg is the loader's
        // to report (as the engine would).
        if (name.endsWith('.md3') || !(error instanceof RemoteError && error.missing)) {
          throw error;
        }
        return undefined;
      }
    }),
  );
  const present = [lower, ...files.filter((f): f is { path: string; bytes: Uint8Array } => !!f)];
  if (!present.some((f) => f.path.endsWith('.skin'))) {
    // No file of the skin asked for. A plain folder lists nothing: look for the usual variants,
    // so that a missing skin names the ones there are.
    const others = await Promise.all(
      COMMON_SKINS.filter((name) => name !== skin).map(async (name) => {
        try {
          await get(new URL(`lower_${name}.skin`, url).href);
          return name;
        } catch (error) {
          if (!(error instanceof RemoteError)) throw error;
          return undefined;
        }
      }),
    );
    const found = others.filter((n): n is string => n !== undefined);
    if (found.length > 0) {
      const player = mount.split('/').filter(Boolean).pop() ?? 'player';
      throw new RemoteError(
        'NOT_FOUND',
        `player ${player} has no skin "${skin}": it has ${found.join(', ')} (of the variants a plain folder is asked for: ${COMMON_SKINS.join(', ')})`,
        { file: url.href, missing: true },
      );
    }
  }
  // The shaders the engine draws each part with: its skin's where it has one (a skin replaces
  // the model's own names, which are not asked for), else the model's own.
  const shaderNames: string[] = [];
  for (const part of PLAYER_PARTS) {
    const model = present.find((f) => f.path === `${mount}${part}.md3`);
    const skinFile = present.find((f) => f.path === `${mount}${part}_${skin}.skin`);
    if (model === undefined) continue;
    let parsedSkin: Skin | undefined;
    if (skinFile !== undefined) {
      try {
        parsedSkin = parseSkin(decodeLatin1(skinFile.bytes), skinFile.path);
      } catch (error) {
        // A broken skin is the loader's to report; the part then uses its own shaders.
        if (!(error instanceof MD3ToonError)) throw error;
      }
    }
    const parsed = parseMD3(model.bytes, {
      file: model.path,
      largeModels: budget.limits.largeModels,
    });
    for (const s of parsed.surfaces) {
      const shader = resolveSurfaceShader(parsedSkin, s.name, s.shaders[0]?.name);
      if (shader !== undefined) shaderNames.push(shader);
    }
  }
  const images = await fetchImages(shaderNames, gameRoot(url, pathname), url, get);
  return [...present, ...images];
}

async function folderFromURL(
  url: URL,
  pathname: string,
  get: Get,
  options: RemoteOptions,
  budget: ContentBudget,
): Promise<RemoteContent['source']> {
  const mount = folderMount(pathname);
  const label = url.href;
  const vfs = new VirtualFS({ budget });
  let listed = options.listing === 'first' ? await folderListing(url, options) : undefined;
  if (!listed) {
    try {
      await vfs.addFiles(await playerFiles(url, pathname, mount, get, options, budget), label);
    } catch (error) {
      if (!(error instanceof RemoteError && error.missing)) throw error;
      listed = options.listing === 'first' ? undefined : await folderListing(url, options);
      if (!listed) throw error;
    }
  }
  if (listed) {
    // Each name is a path below the folder, fetched one escaped segment at a time: a `%` is part
    // of the name, and a name that would leave the folder (`../x`, `//host/x`) is left out.
    const files: VFSFile[] = [];
    for (const name of listed) {
      const at = below(url, name);
      if (at !== undefined) files.push({ path: mount + name, read: () => get(at) });
    }
    await vfs.addFiles(files, label);
  }
  const player = mount.split('/').filter(Boolean).pop() ?? 'player';
  if (!vfs.has(`${mount}lower.md3`)) {
    throw new RemoteError('NOT_FOUND', 'no lower.md3 in this player folder', { file: url.href });
  }
  return { kind: 'content', content: new ContentCache(vfs), label, player };
}

/**
 * The folder's JSON listing (an array of names relative to it), when its URL answers with one;
 * undefined for anything else (an HTML index, an error).
 */
async function folderListing(url: URL, options: RemoteOptions): Promise<string[] | undefined> {
  let response: Response;
  try {
    response = await (options.fetch ?? fetch)(url.href, {
      headers: { accept: 'application/json' },
      ...(options.signal ? { signal: options.signal } : {}),
    });
  } catch {
    if (options.signal?.aborted) throw options.signal.reason;
    return undefined;
  }
  if (!response.ok || !/json/i.test(response.headers.get('content-type') ?? '')) {
    await response.body?.cancel();
    return undefined;
  }
  const list: unknown = await response.json();
  if (!Array.isArray(list) || !list.every((p) => typeof p === 'string')) {
    throw new RemoteError('BAD_URL', 'the folder listing is not a JSON array of file names', {
      file: url.href,
    });
  }
  return list as string[];
}
