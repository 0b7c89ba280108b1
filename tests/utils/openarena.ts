import { existsSync, readFileSync } from 'node:fs';

/**
 * The OpenArena player pack from Debian's `openarena-081-players`. Tests that use it fail (never
 * skip) when it is missing: `.ci/run` installs it. Override the path with MD3TOON_OPENARENA_PK3.
 */
export const OPENARENA_PK3 =
  process.env.MD3TOON_OPENARENA_PK3 ?? '/usr/share/games/openarena/baseoa/pak2-players.pk3';

export function readOpenArenaPk3(): Uint8Array {
  if (!existsSync(OPENARENA_PK3)) {
    throw new Error(
      `OpenArena player pack not found at ${OPENARENA_PK3}: install Debian's openarena-081-players ` +
        '(apt-get install -y openarena-081-players) or set MD3TOON_OPENARENA_PK3',
    );
  }
  return new Uint8Array(readFileSync(OPENARENA_PK3));
}

/** The 12 players of the pack, in name order. */
export const OPENARENA_PLAYERS = [
  'assassin',
  'beret',
  'gargoyle',
  'kyonshi',
  'liz',
  'major',
  'merman',
  'penguin',
  'sergei',
  'skelebot',
  'smarine',
  'tony',
] as const;
