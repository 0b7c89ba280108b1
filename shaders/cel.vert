// Cel shading after the founding report: the ramp coordinate of a vertex is
// dot(normalised vertex normal, light direction), computed per vertex and interpolated; the
// fragment shader samples the ramp without filtering, which draws a hard edge between tones.
precision highp float;
precision highp int;
precision highp isampler2D;

#include <md3_frame_fetch>
#include <md3_animate>
#include <md3_scene_pars_vertex>

uniform vec3 lightDirection; // towards the light, world space (or view space with LIGHT_VIEW)

out vec2 vUv;
#ifdef SHADE_PER_FRAGMENT
out vec3 vNormal;
#else
out float vShade;
#endif

void main() {
  vec3 position;
  vec3 normal;
  md3AnimatedVertex(gl_VertexID, position, normal);
#ifdef LIGHT_VIEW
  vec3 n = normalize(normalMatrix * normal);
#else
  vec3 n = normalize(mat3(modelMatrix) * normal);
#endif
#ifdef SHADE_PER_FRAGMENT
  vNormal = n;
#else
  vShade = dot(n, normalize(lightDirection));
#endif
  vUv = uv;
  vec4 mvPosition = modelViewMatrix * vec4(position, 1.0);
  gl_Position = projectionMatrix * mvPosition;
#include <md3_scene_vertex>
}
