import type { WebGLProgram, WebGLRenderer } from 'three';

/** How many of md3-toon's shader programs {@link keepPrograms} keeps per renderer. */
export const KEPT_PROGRAMS = 32;

const kept = new WeakMap<WebGLRenderer, Set<WebGLProgram>>();

/**
 * Keeps every shader program md3-toon's materials have compiled on `renderer` (the cel, sketch
 * and outline variants, up to `limit`) for as long as the renderer lives. three.js frees a
 * program with the last material using it, so showing one model after another (a batch of
 * pictures, a gallery, a viewer the user drops file after file on) compiles a variant again
 * each time it comes back: 100-230 ms a program on SwiftShader, where a batch's picture takes
 * 300 ms. Call it after drawing (the faces do); it allocates nothing once every program is kept.
 *
 * A kept program is one more use of it: three.js reuses it for any material of the same variant
 * and never frees it while the renderer lives. Past `limit`, programs are freed as three.js does.
 * three.js numbers a ShaderMaterial's shader code while a material uses it: a variant whose code
 * no material uses any more (the page's last sketched view removed) is numbered anew when it
 * comes back, and compiles again. Cel and outline code lives as long as any model is shown.
 */
export function keepPrograms(renderer: WebGLRenderer, limit = KEPT_PROGRAMS): void {
  const programs = renderer.info.programs;
  if (!programs) return;
  let set = kept.get(renderer);
  for (const program of programs) {
    if (!program.name.startsWith('md3-toon')) continue;
    if (set === undefined) {
      set = new Set();
      kept.set(renderer, set);
    }
    if (set.has(program) || set.size >= limit) continue;
    program.usedTimes++;
    set.add(program);
  }
}

/** The programs {@link keepPrograms} keeps on `renderer` (for tests and tools). */
export function keptPrograms(renderer: WebGLRenderer): number {
  return kept.get(renderer)?.size ?? 0;
}
