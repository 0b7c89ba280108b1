/**
 * md3-toon's three.js renderer: the MD3 loader and objects, the cel, sketch and outline
 * materials, players assembled on their tags, Quake 3 content, and snapshots. It imports its
 * GLSL with `?raw`: use it through a bundler (Vite does this out of the box).
 */
export * from './cel-material.js';
export * from './clips.js';
export * from './content.js';
export * from './frame-texture.js';
export * from './md3-loader.js';
export * from './md3-object.js';
export * from './outline.js';
export * from './outline-svg.js';
export * from './player.js';
export * from './program-pool.js';
export * from './ramp-texture.js';
export * from './scene-link.js';
export * from './shadow-materials.js';
export * from './sketch-cpu.js';
export * from './sketch-material.js';
export * from './sketch-texture.js';
export * from './snapshot.js';
export * from './textures.js';
