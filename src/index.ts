/**
 * md3-toon's format library: Quake 3 MD3 models, .skin files, animation.cfg and pk3 archives,
 * as pure TypeScript over bytes and strings (no three.js, no DOM).
 *
 * @example
 * import { parseMD3, PK3Archive } from 'md3-toon';
 * const pk3 = PK3Archive.open(bytes);
 * const lower = parseMD3(pk3.read('models/players/sarge/lower.md3'));
 */
export * from './formats/animation-cfg.js';
export * from './formats/md3/index.js';
export * from './formats/pk3.js';
export * from './formats/shader-path.js';
export * from './formats/skin.js';
export * from './formats/text-error.js';
