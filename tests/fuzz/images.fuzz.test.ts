import { fuzzReaders } from './suite.js';

fuzzReaders('image', [
  ['tga', 6000],
  ['png', 6000],
  ['jpeg', 6000],
]);
