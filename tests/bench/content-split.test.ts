import { describe, expect, it } from 'vitest';
import { type CpuProfile, decodeScriptMap, splitProfile } from '../../bench/content-split.js';

describe('decodeScriptMap', () => {
  it('decodes segments to columns and sources, relative across lines', () => {
    // Line 0: col 0 -> source 0, col 10 -> source 1; line 1: col 4 -> source 1 (no delta), col 5 -> source 0.
    const map = decodeScriptMap({ sources: ['a.ts', 'b.ts'], mappings: 'AAAA,UCAA;IAAA,CDAA' });
    expect(map.lines).toEqual([
      [
        [0, 0],
        [10, 1],
      ],
      [
        [4, 1],
        [5, 0],
      ],
    ]);
  });
});

describe('splitProfile', () => {
  it('puts each sample in its function’s category, by source file or native name', () => {
    const map = decodeScriptMap({
      sources: ['../src/formats/pk3.ts', '../node_modules/three/build/three.module.js'],
      mappings: 'AAAA,UCAA',
    });
    const frame = (functionName: string, url: string, columnNumber = 0) => ({
      functionName,
      url,
      lineNumber: 0,
      columnNumber,
    });
    const profile: CpuProfile = {
      nodes: [
        { id: 1, callFrame: frame('read', 'http://x/a.js', 2) },
        { id: 2, callFrame: frame('render', 'http://x/a.js', 12) },
        { id: 3, callFrame: frame('readPixels', '') },
        { id: 4, callFrame: frame('(idle)', '') },
        { id: 5, callFrame: frame('f', 'http://x/unmapped.js') },
      ],
      samples: [1, 1, 2, 3, 4, 5, 1],
      timeDeltas: [0, 1000, 2000, 3000, 4000, 5000, 6000],
    };
    const split = splitProfile(profile, new Map([['http://x/a.js', map]]));
    expect(split.inflate).toBe(1 + 2);
    expect(split.three).toBe(3);
    expect(split.gpuWait).toBe(4);
    expect(split.idle).toBe(5);
    // The last sample has no next delta: not counted.
    expect(split.other).toBe(6);
  });
});
