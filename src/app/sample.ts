import { type AnimationConfig, parseAnimationCfg } from '../formats/animation-cfg.js';
import { parseMD3 } from '../formats/md3/read.js';
import type { MD3Model } from '../formats/md3/types.js';
import { parseSkin, type Skin } from '../formats/skin.js';

/** The parts of a Quake 3 player, each with its skin. */
export interface PlayerFiles {
  lower: MD3Model;
  upper: MD3Model;
  head: MD3Model;
  skins: { lower: Skin; upper: Skin; head: Skin };
  animation: AnimationConfig;
}

const PARTS = ['lower', 'upper', 'head'] as const;

async function fetchOk(url: string): Promise<Response> {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url}: HTTP ${response.status}`);
  return response;
}

/** Fetches and parses a player folder: `lower.md3`, `upper.md3`, `head.md3`, a skin, animation.cfg. */
export async function fetchPlayer(folder: string, skin = 'default'): Promise<PlayerFiles> {
  const [models, skins, animation] = await Promise.all([
    Promise.all(
      PARTS.map(async (p) => parseMD3(await (await fetchOk(`${folder}/${p}.md3`)).arrayBuffer())),
    ),
    Promise.all(
      PARTS.map(async (p) => {
        const file = `${p}_${skin}.skin`;
        return parseSkin(await (await fetchOk(`${folder}/${file}`)).text(), file);
      }),
    ),
    fetchOk(`${folder}/animation.cfg`).then(async (r) =>
      parseAnimationCfg(await r.text(), 'animation.cfg'),
    ),
  ]);
  return {
    lower: models[0],
    upper: models[1],
    head: models[2],
    skins: { lower: skins[0], upper: skins[1], head: skins[2] },
    animation,
  };
}
