/**
 * What a set of Quake 3 content holds: player models with their skins, LODs, icons and
 * animation.cfg, and the other MD3 models. Built from file names alone; nothing is read.
 */
import { MD3_MAX_LODS } from './md3/constants.js';
import { parseSkinFileName, type Skin, skinShaderFor } from './skin.js';
import { findImage } from './vfs.js';

/** The three models a player is made of, in the order cgame attaches them. */
export const PLAYER_PARTS = ['lower', 'upper', 'head'] as const;
export type PlayerPart = (typeof PLAYER_PARTS)[number];

/** The folder that holds player models. */
export const PLAYERS_FOLDER = 'models/players/';

/** What {@link catalogue} needs from its source: a {@link VirtualFS} or anything listing paths. */
export interface CatalogueSource {
  /** Normalised paths (lowercase, "/"), optionally only those starting with `prefix`. */
  list(prefix?: string): string[];
  has(path: string): boolean;
}

/** One part of a player: its model and the LOD models the renderer would load with it. */
export interface PlayerPartFiles {
  /** e.g. 'models/players/sarge/lower.md3' */
  readonly path: string;
  /**
   * `lower_1.md3`, `lower_2.md3`, ... that exist, lowest level first. R_RegisterMD3 tries each
   * level on its own, so one may be missing while a higher one exists.
   */
  readonly lods: readonly string[];
}

/** A skin variant of a player: `lower_red.skin`, `upper_red.skin`, `head_red.skin`. */
export interface PlayerSkin {
  /** Lowercased variant name: 'default', 'red', 'blue', ... */
  readonly name: string;
  /** The .skin path of each part that has one. */
  readonly files: Readonly<Partial<Record<PlayerPart, string>>>;
  /** All three parts have this variant. */
  readonly complete: boolean;
  /** The image `icon_NAME` resolves to (the UI's "models/players/%s/icon_%s"), if any. */
  readonly icon: string | undefined;
}

export interface PlayerModel {
  /** The folder name, lowercased: 'sarge'. */
  readonly name: string;
  /** 'models/players/sarge/' */
  readonly folder: string;
  readonly parts: Readonly<Record<PlayerPart, PlayerPartFiles>>;
  /** LOD levels (1, 2) that all three parts have. */
  readonly lodLevels: readonly number[];
  /** Variants in name order, 'default' first. */
  readonly skins: readonly PlayerSkin[];
  /** 'models/players/sarge/animation.cfg', when present. */
  readonly animationCfg: string | undefined;
}

/** An MD3 that is not a player part, with its LOD models. */
export interface CatalogueModel {
  readonly path: string;
  /** `NAME_1.md3`, `NAME_2.md3` that exist beside it, lowest level first. */
  readonly lods: readonly string[];
}

/** Stable codes of {@link CatalogueDiagnostic}. */
export type CatalogueDiagnosticCode =
  /** A player folder lacks lower.md3, upper.md3 or head.md3: no player (its MD3s are models). */
  | 'MISSING_PART'
  /** A skin variant exists for some parts only: cgame cannot load it. */
  | 'INCOMPLETE_SKIN'
  /** A player has no complete 'default' skin, which cgame falls back to. */
  | 'NO_DEFAULT_SKIN'
  /** A .skin cgame never loads: not named PART_VARIANT.skin, or in a sub-folder. */
  | 'STRAY_SKIN';

/** An oddity found while cataloguing, reported instead of thrown. */
export interface CatalogueDiagnostic {
  readonly code: CatalogueDiagnosticCode;
  /** The file or folder concerned. */
  readonly path: string;
  readonly message: string;
}

export interface Catalogue {
  /** Players in name order. */
  readonly players: readonly PlayerModel[];
  /** Every other MD3, by path, LOD files folded into their base model. */
  readonly models: readonly CatalogueModel[];
  readonly diagnostics: readonly CatalogueDiagnostic[];
}

/** The files of one `models/players/NAME/` folder. */
interface Folder {
  /** Base names of files directly in the folder. */
  readonly files: Set<string>;
  /** Paths of files in its sub-folders. */
  readonly nested: string[];
}

/** `NAME_1` .. `NAME_{MD3_MAX_LODS - 1}`. */
const LOD_LEVELS = Array.from({ length: MD3_MAX_LODS - 1 }, (_, i) => i + 1);
const LOD_SUFFIX = /_([1-9])\.md3$/;

/**
 * Lists the players and other models of a set of content.
 *
 * A player is a `models/players/NAME/` folder with lower.md3, upper.md3 and head.md3 (cg_players.c
 * CG_RegisterClientModelname); its skins are the variants of `PART_VARIANT.skin` files there
 * (read with parseSkinFileName), complete when all three parts have one. Everything else ending
 * in .md3, anywhere, is a model, with `NAME_N.md3` files folded in as its LODs. Oddities are
 * returned as diagnostics, never thrown.
 *
 * @example
 * const { players } = catalogue(vfs);
 * players.map((p) => `${p.name}: ${p.skins.filter((s) => s.complete).map((s) => s.name)}`);
 */
export function catalogue(source: CatalogueSource): Catalogue {
  const paths = source.list();
  const diagnostics: CatalogueDiagnostic[] = [];
  const folders = playerFolders(paths);
  const players: PlayerModel[] = [];
  const playerFiles = new Set<string>();

  for (const [name, folder] of [...folders].sort(([a], [b]) => (a < b ? -1 : 1))) {
    const dir = `${PLAYERS_FOLDER}${name}/`;
    for (const path of folder.nested) {
      if (path.endsWith('.skin')) {
        diagnostics.push({
          code: 'STRAY_SKIN',
          path,
          message: `${path}: skin in a sub-folder of player ${name}, where ioquake3's cgame never looks`,
        });
      }
    }
    const missing = PLAYER_PARTS.filter((part) => !folder.files.has(`${part}.md3`));
    if (missing.length > 0) {
      const hasPlayerFiles =
        PLAYER_PARTS.some((part) => folder.files.has(`${part}.md3`)) ||
        [...folder.files].some((f) => f.endsWith('.skin') || f === 'animation.cfg');
      if (hasPlayerFiles) {
        diagnostics.push({
          code: 'MISSING_PART',
          path: dir,
          message: `${dir}: no ${missing.map((p) => `${p}.md3`).join(', ')}, so no player`,
        });
      }
      continue;
    }
    const player = readPlayer(source, name, dir, folder, diagnostics);
    players.push(player);
    for (const part of PLAYER_PARTS) {
      playerFiles.add(player.parts[part].path);
      for (const lod of player.parts[part].lods) playerFiles.add(lod);
    }
  }

  return { players, models: otherModels(paths, playerFiles), diagnostics };
}

/**
 * The shader a surface is drawn with, as R_AddMD3Surfaces picks it: with a skin, the skin's entry
 * for the surface (matched by skin.ts normalizeSurfaceName, so LOD names like "u_torso_1" find
 * "u_torso"); without one, the model's own shader name. Undefined where the engine draws its
 * default shader: no skin entry, an empty path, or a surface with no shader.
 *
 * @param modelShaderName - the surface's shader name in the MD3 (the first, for skin number 0)
 *
 * @example
 * resolveSurfaceShader(skin, 'h_head_1', 'models/players/sarge/head') // skin's h_head entry
 * resolveSurfaceShader(undefined, 'w_barrel', 'models\\weapons2\\gun')   // 'models\\weapons2\\gun'
 */
export function resolveSurfaceShader(
  skin: Skin | undefined,
  surfaceName: string,
  modelShaderName: string | undefined,
): string | undefined {
  const shader = skin === undefined ? modelShaderName : skinShaderFor(skin, surfaceName);
  return shader === undefined || shader === '' ? undefined : shader;
}

/** Groups paths under models/players/ by folder name; files directly in models/players/ are ignored. */
function playerFolders(paths: readonly string[]): Map<string, Folder> {
  const folders = new Map<string, Folder>();
  for (const path of paths) {
    if (!path.startsWith(PLAYERS_FOLDER)) continue;
    const rest = path.slice(PLAYERS_FOLDER.length).split('/');
    if (rest.length < 2) continue;
    let folder = folders.get(rest[0]);
    if (folder === undefined) {
      folder = { files: new Set(), nested: [] };
      folders.set(rest[0], folder);
    }
    if (rest.length === 2) folder.files.add(rest[1]);
    else folder.nested.push(path);
  }
  return folders;
}

function readPlayer(
  source: CatalogueSource,
  name: string,
  dir: string,
  folder: Folder,
  diagnostics: CatalogueDiagnostic[],
): PlayerModel {
  const parts = {} as Record<PlayerPart, PlayerPartFiles>;
  for (const part of PLAYER_PARTS) {
    const lods = LOD_LEVELS.filter((n) => folder.files.has(`${part}_${n}.md3`)).map(
      (n) => `${dir}${part}_${n}.md3`,
    );
    parts[part] = { path: `${dir}${part}.md3`, lods };
  }
  const lodLevels = LOD_LEVELS.filter((n) =>
    PLAYER_PARTS.every((part) => folder.files.has(`${part}_${n}.md3`)),
  );

  const variants = new Map<string, Partial<Record<PlayerPart, string>>>();
  for (const file of [...folder.files].sort()) {
    if (!file.endsWith('.skin')) continue;
    const parsed = parseSkinFileName(file);
    const part = PLAYER_PARTS.find((p) => p === parsed?.part);
    if (parsed === undefined || part === undefined) {
      diagnostics.push({
        code: 'STRAY_SKIN',
        path: `${dir}${file}`,
        message: `${dir}${file}: not named lower_, upper_ or head_VARIANT.skin, so ioquake3's cgame never loads it`,
      });
      continue;
    }
    const files = variants.get(parsed.skin) ?? {};
    files[part] = `${dir}${file}`;
    variants.set(parsed.skin, files);
  }

  const skins: PlayerSkin[] = [...variants]
    .sort(([a], [b]) => (a === 'default' ? -1 : b === 'default' ? 1 : a < b ? -1 : 1))
    .map(([skin, files]) => {
      const complete = PLAYER_PARTS.every((part) => files[part] !== undefined);
      if (!complete) {
        const lacking = PLAYER_PARTS.filter((part) => files[part] === undefined);
        diagnostics.push({
          code: 'INCOMPLETE_SKIN',
          path: dir,
          message: `${dir}: skin '${skin}' has no ${lacking.map((p) => `${p}_${skin}.skin`).join(', ')}`,
        });
      }
      return { name: skin, files, complete, icon: findImage(source, `${dir}icon_${skin}`) };
    });
  if (!skins.some((s) => s.name === 'default' && s.complete)) {
    diagnostics.push({
      code: 'NO_DEFAULT_SKIN',
      path: dir,
      message: `${dir}: no complete 'default' skin`,
    });
  }

  const animationCfg = folder.files.has('animation.cfg') ? `${dir}animation.cfg` : undefined;
  return { name, folder: dir, parts, lodLevels, skins, animationCfg };
}

/** MD3s outside the players' parts, each `X_N.md3` folded into `X.md3` when that exists. */
function otherModels(paths: readonly string[], playerFiles: ReadonlySet<string>): CatalogueModel[] {
  const md3 = paths.filter((p) => p.endsWith('.md3') && !playerFiles.has(p));
  const all = new Set(md3);
  const lodsOf = new Map<string, string[]>();
  const lodFiles = new Set<string>();
  for (const path of md3) {
    const match = LOD_SUFFIX.exec(path);
    if (match === null) continue;
    const level = Number(match[1]);
    const base = `${path.slice(0, match.index)}.md3`;
    if (!LOD_LEVELS.includes(level) || !all.has(base)) continue;
    lodFiles.add(path);
    const list = lodsOf.get(base) ?? [];
    list.push(path);
    lodsOf.set(base, list);
  }
  return md3
    .filter((p) => !lodFiles.has(p))
    .sort()
    .map((path) => ({ path, lods: (lodsOf.get(path) ?? []).sort() }));
}

/** What to show of some content: a player by name, or a model by path. */
export type Pick = { readonly player: string } | { readonly model: string };

/**
 * What to show first of some content, the same for the page, the element and the CLI: its
 * first player by name, else its first model by path; undefined when it holds no MD3 at all.
 */
export function defaultPick(cat: Catalogue): Pick | undefined {
  const player = cat.players[0]?.name;
  if (player !== undefined) return { player };
  const model = cat.models[0]?.path;
  return model === undefined ? undefined : { model };
}
