// Sketch rendering, the founding report's method: the CPU has cut every triangle along the
// shading value's bucket boundaries (src/geometry/subdivide/), and each bucket is drawn on its
// own with its stroke texture. The cut mesh changes whenever the frame or the light does, so its
// vertices come from a float texture by gl_VertexID (two texels each: x, y, z, s and u, v): a
// texture is uploaded at draw time, after the cut made in onBeforeRender, where a vertex buffer
// would be uploaded a frame late.
precision highp float;
precision highp int;
precision highp sampler2D;

uniform sampler2D sketchVertices;

#include <md3_scene_pars_vertex>

out vec2 vUv;
out float vShade;
out vec3 vObject;

vec4 sketchTexel(int i) {
  int width = textureSize(sketchVertices, 0).x;
  return texelFetch(sketchVertices, ivec2(i % width, i / width), 0);
}

void main() {
  vec4 a = sketchTexel(gl_VertexID * 2);
  vec4 b = sketchTexel(gl_VertexID * 2 + 1);
  vShade = a.w;
  vUv = b.xy;
  vObject = a.xyz;
  vec3 position = a.xyz;
  vec4 mvPosition = modelViewMatrix * vec4(position, 1.0);
  gl_Position = projectionMatrix * mvPosition;
#include <md3_scene_vertex>
}
