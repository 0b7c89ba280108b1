/**
 * The `<md3-viewer>` element class for bundlers (`md3-toon/element`), with three.js as a peer
 * dependency. Nothing is defined on import: call `defineMD3Viewer()` (optionally under another
 * tag name).
 *
 * @example
 * import { defineMD3Viewer } from 'md3-toon/element';
 * defineMD3Viewer();
 */
export {
  defineMD3Viewer,
  errorCode,
  MD3ViewerElement,
  type MD3ViewerErrorCode,
  type MD3ViewerErrorDetail,
  type MD3ViewerEventMap,
  type MD3ViewerLoadDetail,
  type MD3ViewerProgressDetail,
} from './md3-viewer.js';
export { SharedRenderer, sharedRenderer } from './shared-renderer.js';
