import { PLAYER_PARTS } from '../formats/catalogue.js';
import { printable } from './common.js';
import type { PlayerInput } from './content-input.js';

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
}

export function summarizePlayer(file: string, input: PlayerInput): PlayerSummary {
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
  };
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
  return `${lines.map(printable).join('\n')}\n`;
}
