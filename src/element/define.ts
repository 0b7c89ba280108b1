/**
 * The standalone module (`dist/md3-viewer.js`, three.js bundled in): importing it defines
 * `<md3-viewer>`. Defining it a second time (two copies on one page) does nothing.
 *
 * ```html
 * <script type="module" src="md3-viewer.js"></script>
 * <md3-viewer src="models/players/sergei/" mode="sketch"></md3-viewer>
 * ```
 */
import { defineMD3Viewer } from './md3-viewer.js';

defineMD3Viewer();

export * from './md3-viewer.js';
