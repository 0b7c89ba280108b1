/**
 * md3-toon for bundlers (Vite, webpack, esbuild: the package's `browser` entry and
 * `md3-toon/browser`): the format library, the three.js renderer (loader, materials, players,
 * outlines, sketch rendering) and the `<md3-viewer>` element class, with three.js as a peer
 * dependency. Nothing is defined on import: call `defineMD3Viewer()`.
 *
 * @example
 * import { defineMD3Viewer, MD3Loader, createCelMaterial } from 'md3-toon/browser';
 * defineMD3Viewer();
 */

export * from './element/index.js';
export * from './index.js';
export * from './three/index.js';
export {
  ContentLoader,
  type ContentLoadOptions,
  type LoadedContent,
} from './view/content-loader.js';
export { fetchBytes, loadFromURL, RemoteError, type RemoteErrorCode } from './view/remote.js';
export { type Source, Stage } from './view/stage.js';
