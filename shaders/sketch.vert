// Sketch rendering, per-pixel ("GPU") variant: the same shading value s = dot(N, L) as the cel
// pass, interpolated, and the fragment shader picks the stroke texture ("bucket") from it.
// The normal is that of the vertex's welded representative, so vertices split at a UV seam get
// one s: the CPU subdivision (sketch-cpu.vert) cuts on it, and the two must agree.
precision highp float;
precision highp int;
precision highp isampler2D;

#include <md3_frame_fetch>
#include <md3_animate>
#include <md3_sketch_light>
#include <md3_scene_pars_vertex>

in int md3Rep;

out vec2 vUv;
out float vShade;
out vec3 vObject;

void main() {
  vec3 position = md3AnimatedPosition(gl_VertexID);
  vShade = sketchShade(md3AnimatedNormal(md3Rep));
  vUv = uv;
  vObject = position;
  vec4 mvPosition = modelViewMatrix * vec4(position, 1.0);
  gl_Position = projectionMatrix * mvPosition;
#include <md3_scene_vertex>
}
