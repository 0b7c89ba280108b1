export * from './constants.js';
export * from './coords.js';
export * from './diagnostics.js';
export * from './errors.js';
export * from './normals.js';
export * from './read.js';
export * from './records.js';
export type * from './types.js';
export * from './write.js';
