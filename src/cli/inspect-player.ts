import { catalogue, PLAYER_PARTS, type PlayerPart } from '../formats/catalogue.js';
import { missingPartTags, readShaderScripts, surfaceImage } from '../formats/content-check.js';
import { MD3ToonError, messageOf } from '../formats/error.js';
import { diagnoseLODs, diagnoseMD3 } from '../formats/md3/diagnostics.js';
import { parseMD3 } from '../formats/md3/read.js';
import type { MD3Model } from '../formats/md3/types.js';
import { buildShaderLibrary, type ShaderLibrary } from '../formats/shader-script.js';
import { parseSkin, type Skin } from '../formats/skin.js';
import { printable } from './common.js';
import type { PlayerInput } from './content-input.js';

/** A finding about a player: its code, the file (or `file: surface`) and a line saying it. */
export interface PlayerFinding {
  code: string;
  where: string;
  message: string;
}

/** What a skin of the player lacks: its part, the surface (when one), and why. */
export interface MissingItem extends PlayerFinding {
  skin: string;
  part: PlayerPart;
}

/** What `md3-toon inspect` reports about a player (`archive.pk3:models/players/NAME`, a folder). */
export interface PlayerSummary {
  kind: 'player';
  /** The argument as given. */
  file: string;
  name: string;
  folder: string;
  parts: Record<
    'lower' | 'upper' | 'head',
    { file: string; frames: number; surfaces: number; tags: string[]; lods: string[] }
  >;
  /** Skin variants, `default` first; `complete` when all three parts have one. */
  skins: { name: string; complete: boolean; icon: string | null }[];
  lodLevels: number[];
  /**
   * Each file of the player's folder and the source it resolves to (the .pk3, .pk3dir or
   * folder given, as mounted), in path order: with several packs stacked, which one won.
   */
  sources: Record<string, string>;
  /** animation.cfg's animations (frames after the legs' skip), or null without the file. */
  animations:
    | {
        name: string;
        firstFrame: number;
        numFrames: number;
        loopFrames: number;
        fps: number;
        reversed: boolean;
      }[]
    | null;
  /**
   * What may draw or play wrongly: the folder's (incomplete or stray skins, no default skin, no
   * animation.cfg), each part's models (the engine's limits, LODs that differ) and missing
   * attachment tags. The same codes the renderer reports.
   */
  diagnostics: PlayerFinding[];
  /**
   * Per skin, what the game would draw with its default shader or not at all: a part's missing
   * or unreadable .skin (`MISSING_SKIN`, `BAD_SKIN`), a surface with no shader (`NO_SHADER`) or
   * whose image is not there (`MISSING_IMAGE`), and a missing `icon_SKIN` (`MISSING_ICON`).
   */
  missing: MissingItem[];
}

/**
 * The summary of a player: its parts, skins, LODs, sources and animations, and what `inspect`
 * finds wrong with it (diagnostics, and per skin what is missing), read from its content.
 */
export async function summarizePlayer(file: string, input: PlayerInput): Promise<PlayerSummary> {
  const { player, models, animation } = input;
  const part = (name: 'lower' | 'upper' | 'head') => ({
    file: player.parts[name].path,
    frames: models[name].frames.length,
    surfaces: models[name].surfaces.length,
    tags: models[name].tags.names,
    lods: [...player.parts[name].lods],
  });
  return {
    kind: 'player',
    file,
    name: player.name,
    folder: player.folder,
    parts: { lower: part('lower'), upper: part('upper'), head: part('head') },
    skins: player.skins.map((s) => ({ name: s.name, complete: s.complete, icon: s.icon ?? null })),
    lodLevels: [...player.lodLevels],
    sources: Object.fromEntries(
      input.vfs.list(player.folder).map((path) => [path, input.vfs.sourceOf(path) ?? '']),
    ),
    animations: animation
      ? animation.animations.map((a) => ({
          name: a.name,
          firstFrame: a.firstFrame,
          numFrames: a.numFrames,
          loopFrames: a.loopFrames,
          fps: a.fps,
          reversed: a.reversed,
        }))
      : null,
    ...(await checkPlayer(input)),
  };
}

/** Reads a model for the checks; undefined (with a finding) for one that does not parse. */
async function readModel(
  input: PlayerInput,
  path: string,
  findings: PlayerFinding[],
): Promise<MD3Model | undefined> {
  try {
    return parseMD3(await input.vfs.read(path), {
      file: path,
      largeModels: input.vfs.budget.limits.largeModels,
    });
  } catch (error) {
    if (!(error instanceof MD3ToonError)) throw error;
    findings.push({
      code: 'BAD_LOD',
      where: path,
      message: `${messageOf(error)}; this LOD is left out`,
    });
    return undefined;
  }
}

/** The player's diagnostics and, per skin, what is missing (see {@link PlayerSummary}). */
async function checkPlayer(
  input: PlayerInput,
): Promise<Pick<PlayerSummary, 'diagnostics' | 'missing'>> {
  const { vfs, player, models } = input;
  const diagnostics: PlayerFinding[] = catalogue(vfs)
    .diagnostics.filter((d) => d.path.startsWith(player.folder))
    .map((d) => ({ code: d.code, where: d.path, message: d.message }));
  if (!player.animationCfg) {
    diagnostics.push({
      code: 'NO_ANIMATION_CFG',
      where: player.folder,
      message: `${player.folder}: no animation.cfg; the player stands at frame 0`,
    });
  }
  const partModels = new Map<PlayerPart, { files: string[]; models: MD3Model[] }>();
  for (const part of PLAYER_PARTS) {
    const base = player.parts[part].path;
    const files = [base];
    const read = [models[part]];
    for (const lod of player.parts[part].lods) {
      const model = await readModel(input, lod, diagnostics);
      if (model) {
        files.push(lod);
        read.push(model);
      }
    }
    for (const d of diagnoseMD3(models[part])) {
      diagnostics.push({ code: d.code, where: base, message: `${base}: ${d.message}` });
    }
    if (read.length > 1) {
      for (const d of diagnoseLODs(read[0], read.slice(1))) {
        diagnostics.push({ code: 'BAD_LOD', where: base, message: `${base}: ${d.message}` });
      }
    }
    diagnostics.push(...missingPartTags(part, files, read));
    partModels.set(part, { files, models: read });
  }
  const library = buildShaderLibrary(await readShaderScripts(vfs));
  const missing: MissingItem[] = [];
  for (const variant of player.skins) {
    for (const part of PLAYER_PARTS) {
      const skin = await readSkin(input, variant.name, part, variant.files[part], missing);
      if (skin === undefined) continue;
      missing.push(
        ...missingImages(
          library,
          skin,
          part,
          variant.name,
          partModels.get(part),
          vfs.has.bind(vfs),
        ),
      );
    }
    if (variant.icon === undefined) {
      missing.push({
        code: 'MISSING_ICON',
        skin: variant.name,
        part: 'head',
        where: player.folder,
        message: `${player.folder}: no icon_${variant.name} image; the game's menus and scoreboard show none`,
      });
    }
  }
  if (player.skins.length === 0) {
    diagnostics.push({
      code: 'NO_SKIN_FILES',
      where: player.folder,
      message: `${player.folder}: no .skin files: drawn with the models' own shaders; the game refuses this player (cgame falls back to its default model)`,
    });
    // No .skin at all: the parts are drawn with their own shaders (as the renderer does).
    for (const part of PLAYER_PARTS) {
      missing.push(
        ...missingImages(
          library,
          undefined,
          part,
          'default',
          partModels.get(part),
          vfs.has.bind(vfs),
        ),
      );
    }
  }
  return { diagnostics, missing };
}

/** A part's .skin of a variant, parsed; undefined (with what is missing) when it is not there or bad. */
async function readSkin(
  input: PlayerInput,
  skin: string,
  part: PlayerPart,
  path: string | undefined,
  missing: MissingItem[],
): Promise<Skin | undefined> {
  const folder = input.player.folder;
  if (path === undefined) {
    missing.push({
      code: 'MISSING_SKIN',
      skin,
      part,
      where: folder,
      message: `${folder}: no ${part}_${skin}.skin; ${part} uses its own shaders`,
    });
    return undefined;
  }
  try {
    return parseSkin(await input.vfs.readText(path), path);
  } catch (error) {
    if (!(error instanceof MD3ToonError)) throw error;
    missing.push({ code: 'BAD_SKIN', skin, part, where: path, message: messageOf(error) });
    return undefined;
  }
}

/** The surfaces of a part's models that draw with no image under `skin`, each message once. */
function missingImages(
  library: ShaderLibrary,
  skin: Skin | undefined,
  part: PlayerPart,
  variant: string,
  read: { files: string[]; models: MD3Model[] } | undefined,
  has: (path: string) => boolean,
): MissingItem[] {
  const found: MissingItem[] = [];
  const seen = new Set<string>();
  read?.models.forEach((model, i) => {
    for (const surface of model.surfaces) {
      const image = surfaceImage(library, skin, surface, read.files[i], has);
      if (image.found || seen.has(image.diagnostic.message)) continue;
      seen.add(image.diagnostic.message);
      found.push({ ...image.diagnostic, skin: variant, part });
    }
  });
  return found;
}

export function formatPlayer(s: PlayerSummary): string {
  const lines = [
    `${s.file}: player ${s.name} (${s.folder})`,
    ...PLAYER_PARTS.map((p) => {
      const x = s.parts[p];
      return `  ${p}: ${x.file}, ${x.frames} frames, ${x.surfaces} surfaces, tags ${x.tags.join(' ') || '-'}${x.lods.length ? `, LODs ${x.lods.join(' ')}` : ''}`;
    }),
    `  skins: ${s.skins.map((k) => (k.complete ? k.name : `${k.name} (incomplete)`)).join(', ')}`,
    `  animations: ${s.animations ? s.animations.length : 'none (no animation.cfg)'}`,
  ];
  const bySource = new Map<string, string[]>();
  for (const [path, source] of Object.entries(s.sources)) {
    const name = path.startsWith(s.folder) ? path.slice(s.folder.length) : path;
    bySource.set(source, [...(bySource.get(source) ?? []), name]);
  }
  for (const [source, names] of bySource) lines.push(`  from ${source}: ${names.join(' ')}`);
  lines.push(`  diagnostics: ${s.diagnostics.length || '(none)'}`);
  for (const d of s.diagnostics) lines.push(`    ${d.code}: ${d.message}`);
  lines.push(`  missing: ${s.missing.length || '(none)'}`);
  for (const m of s.missing) lines.push(`    skin ${m.skin}, ${m.part}: ${m.code}: ${m.message}`);
  return `${lines.map(printable).join('\n')}\n`;
}
