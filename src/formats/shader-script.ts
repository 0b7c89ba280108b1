export * from './shader-script/index.js';
