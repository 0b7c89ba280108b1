/**
 * md3-toon's format library: Quake 3 MD3 models, .skin files, animation.cfg, shader scripts,
 * TGA images, pk3 archives and a virtual file system over them, as pure TypeScript over bytes
 * and strings (no three.js, no DOM).
 *
 * @example
 * import { catalogue, parseMD3, VirtualFS } from 'md3-toon';
 * const vfs = new VirtualFS();
 * vfs.addPK3(bytes, 'pak2-players.pk3');
 * catalogue(vfs).players.map((p) => p.name);
 * const lower = parseMD3(await vfs.read('models/players/sarge/lower.md3'));
 */
export * from './formats/animation-cfg.js';
export * from './formats/budget.js';
export * from './formats/catalogue.js';
export {
  MD3ToonError,
  type MD3ToonErrorCategory,
  type MD3ToonErrorOptions,
} from './formats/error.js';
export * from './formats/image.js';
export * from './formats/md3/index.js';
export * from './formats/mount.js';
export * from './formats/pk3.js';
export * from './formats/shader-path.js';
export * from './formats/shader-script.js';
export * from './formats/skin.js';
export * from './formats/text-error.js';
export * from './formats/tga.js';
export * from './formats/vfs.js';
