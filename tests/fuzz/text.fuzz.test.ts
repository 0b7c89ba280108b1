import { fuzzReaders } from './suite.js';

fuzzReaders('text', [
  ['skin', 4000],
  ['animation', 3000],
  ['shader', 1500],
]);
