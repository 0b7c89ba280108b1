import type { WebGLProgram, WebGLRenderer } from 'three';
import { describe, expect, it } from 'vitest';
import { keepPrograms, keptPrograms } from '../../src/three/program-pool.js';

/** A renderer as keepPrograms sees it: its programs, each with a name and a use count. */
function fakeRenderer(names: string[]) {
  const programs = names.map((name) => ({ name, usedTimes: 1 }) as unknown as WebGLProgram);
  const renderer = { info: { programs } } as unknown as WebGLRenderer;
  return { renderer, programs };
}

describe('keepPrograms', () => {
  it("keeps each of md3-toon's programs once, and no other", () => {
    const { renderer, programs } = fakeRenderer([
      'md3-toon cel',
      'MeshBasicMaterial',
      'md3-toon outline',
    ]);
    keepPrograms(renderer);
    keepPrograms(renderer);
    expect(programs.map((p) => p.usedTimes)).toEqual([2, 1, 2]);
    expect(keptPrograms(renderer)).toBe(2);
    // A program made later (another variant) is kept when it appears.
    programs.push({ name: 'md3-toon cel', usedTimes: 1 } as unknown as WebGLProgram);
    keepPrograms(renderer);
    expect(programs.map((p) => p.usedTimes)).toEqual([2, 1, 2, 2]);
  });

  it('keeps no more than the limit: past it, programs are freed as three.js frees them', () => {
    const { renderer, programs } = fakeRenderer(['md3-toon a', 'md3-toon b', 'md3-toon c']);
    keepPrograms(renderer, 2);
    expect(programs.map((p) => p.usedTimes)).toEqual([2, 2, 1]);
    expect(keptPrograms(renderer)).toBe(2);
  });

  it('keeps per renderer', () => {
    const a = fakeRenderer(['md3-toon cel']);
    const b = fakeRenderer(['md3-toon cel']);
    keepPrograms(a.renderer);
    expect(keptPrograms(a.renderer)).toBe(1);
    expect(keptPrograms(b.renderer)).toBe(0);
    expect(b.programs[0].usedTimes).toBe(1);
  });
});
