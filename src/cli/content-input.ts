/**
 * What `md3-toon render` and `inspect` are pointed at when it is a player, not one .md3:
 * `archive.pk3:models/players/NAME`, `game-folder:models/players/NAME`, or a
 * `models/players/NAME/` folder on disk, over any `--pak` sources. Checked here with the format
 * library (the player exists, has the skin, its parts parse), so bad input fails with one line
 * before any browser starts.
 */
import { type AnimationConfig, parseAnimationCfg } from '../formats/animation-cfg.js';
import { catalogue, PLAYER_PARTS, type PlayerModel } from '../formats/catalogue.js';
import { parseMD3 } from '../formats/md3/read.js';
import type { MD3Model } from '../formats/md3/types.js';
import type { VirtualFS } from '../formats/vfs.js';
import { noteModel, type Stack } from './content-stack.js';

export interface PlayerInput {
  vfs: VirtualFS;
  player: PlayerModel;
  /** Parsed parts, for the summary and checks. */
  models: { lower: MD3Model; upper: MD3Model; head: MD3Model };
  animation: AnimationConfig | undefined;
}

/**
 * The player `name` of the stack, checked: it exists, has `skin` (unless it has no skin files
 * at all and `skin` is `default`: the page draws it with its models' own shaders, as the
 * renderer does given no skin; or `skin` is undefined), its parts parse.
 *
 * @throws Error with a one-line message naming what is missing and what there is
 */
export async function readPlayer(
  stack: Stack,
  name: string,
  skin: string | undefined,
): Promise<PlayerInput> {
  // One load: what it inflates is counted on its own, as the page's loadPlayer does.
  const vfs = stack.vfs.forLoad();
  const { players } = catalogue(vfs);
  const player = players.find((p) => p.name === name.toLowerCase());
  if (!player) {
    throw new Error(
      `no player "${name}" (models/players/NAME/ with lower, upper and head.md3)${players.length ? `; there are ${players.map((p) => p.name).join(', ')}` : ''}`,
    );
  }
  const skinless = player.skins.length === 0 && skin === 'default';
  if (skin !== undefined && !skinless && !player.skins.some((s) => s.name === skin)) {
    throw new Error(
      `player ${player.name} has no skin "${skin}": ${player.skins.map((s) => s.name).join(', ') || 'none'}`,
    );
  }
  const read = async (path: string) =>
    parseMD3(await vfs.read(path), { file: path, largeModels: vfs.budget.limits.largeModels });
  const parts = await Promise.all(PLAYER_PARTS.map((part) => read(player.parts[part].path)));
  // Their shader names kept for the files a picture needs (neededFiles): parsed once.
  for (const [i, part] of PLAYER_PARTS.entries()) {
    noteModel(stack, player.parts[part].path, parts[i]);
  }
  const [lower, upper, head] = parts;
  const animation = player.animationCfg
    ? parseAnimationCfg(await vfs.readText(player.animationCfg), player.animationCfg)
    : undefined;
  return { vfs, player, models: { lower, upper, head }, animation };
}
