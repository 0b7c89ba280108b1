/**
 * What the page and the element show first of some content when nothing in it was named: its
 * players by name, each with the skin asked for where it has it (else its default, else its
 * first), then its models by path; the first that loads wins, as a pack's first player may lack
 * what the others have.
 */
import type { Source } from './stage.js';

type ContentSource = Extract<Source, { kind: 'content' }>;

/** How many of a content's players and models are tried before giving up. */
export const FIRST_TRIES = 8;

/**
 * The sources to try, in order, for `content` (its `player` and `model` ignored), at most
 * {@link FIRST_TRIES}.
 */
export function sourcesToTry(content: ContentSource, skin: string): ContentSource[] {
  const { player: _player, model: _model, ...base } = content;
  const { players, models } = content.content.catalogue();
  const out: ContentSource[] = [];
  for (const p of players) {
    const has = (name: string) => p.skins.some((s) => s.name === name);
    const fallback = has(skin) ? undefined : has('default') ? 'default' : p.skins[0]?.name;
    out.push({
      ...base,
      player: p.name,
      ...(fallback === undefined ? {} : { settings: { ...base.settings, skin: fallback } }),
    });
  }
  for (const m of models) out.push({ ...base, model: m.path });
  return out.slice(0, FIRST_TRIES);
}
