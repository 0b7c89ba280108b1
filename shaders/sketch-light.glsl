// s = dot(N, L) as the cel pass computes it: the normal in world space (or view space with
// LIGHT_VIEW, where the light follows the camera), renormalised, against the light direction.
uniform vec3 lightDirection;

float sketchShade(vec3 normal) {
#ifdef LIGHT_VIEW
  vec3 n = normalize(normalMatrix * normal);
#else
  vec3 n = normalize(mat3(modelMatrix) * normal);
#endif
  return dot(n, normalize(lightDirection));
}
