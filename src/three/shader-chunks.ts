import frameFetch from '../../shaders/frame-fetch.glsl?raw';
import animate from '../../shaders/md3-animate.glsl?raw';
import sceneFragment from '../../shaders/scene-fragment.glsl?raw';
import sceneParsFragment from '../../shaders/scene-pars-fragment.glsl?raw';
import sceneParsVertex from '../../shaders/scene-pars-vertex.glsl?raw';
import sceneVertex from '../../shaders/scene-vertex.glsl?raw';
import sketchLight from '../../shaders/sketch-light.glsl?raw';

const CHUNKS: Record<string, string> = {
  md3_frame_fetch: frameFetch,
  md3_animate: animate,
  md3_sketch_light: sketchLight,
  md3_scene_pars_vertex: sceneParsVertex,
  md3_scene_vertex: sceneVertex,
  md3_scene_pars_fragment: sceneParsFragment,
  md3_scene_fragment: sceneFragment,
};

/**
 * Resolves `#include <md3_*>` lines with the project's GLSL chunks (three.js resolves its own
 * chunks, such as `<colorspace_fragment>`, itself).
 */
export function resolveIncludes(source: string): string {
  return source.replace(/^[ \t]*#include <(md3_\w+)>/gm, (_, name: string) => {
    const chunk = CHUNKS[name];
    if (chunk === undefined) throw new Error(`md3-toon: unknown shader chunk <${name}>`);
    return chunk;
  });
}
