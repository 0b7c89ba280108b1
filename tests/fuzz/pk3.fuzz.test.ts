import { fuzzReaders } from './suite.js';

fuzzReaders('pk3', [['pk3', 1500]]);
