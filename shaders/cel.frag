precision highp float;

uniform sampler2D ramp;
uniform vec3 lightDirection;
#include <md3_scene_pars_fragment>
#ifdef USE_TEXTURE
uniform sampler2D map;
#endif
// The shader script's alphaFunc / blendFunc read the texture's alpha, flat colour or not.
uniform sampler2D alphaMap;
// -1: no alpha test; 0: GT0, 1: LT128, 2: GE128 (the engine's tests). A uniform, not a define:
// alpha-tested surfaces share the opaque ones' program.
uniform int alphaFunc;

in vec2 vUv;
#ifdef SHADE_PER_FRAGMENT
in vec3 vNormal;
#else
in float vShade;
#endif

void main() {
#ifdef SHADE_PER_FRAGMENT
  float shade = dot(normalize(vNormal), normalize(lightDirection));
#else
  float shade = vShade;
#endif
  // In a shadow of the scene: the darkest tone, as facing away from the light.
  if (md3Lit() < 0.5) shade = 0.0;
  // The ramp covers dot in [0, 1]; facing away from the light reads its first texel.
  vec3 tone = texture(ramp, vec2(clamp(shade, 0.0, 1.0), 0.5)).rgb;
#ifdef USE_TEXTURE
  // The ramp is then a grey scale: the texture's own colours, darkened per tone.
  tone *= texture(map, vUv).rgb;
#endif
  tone *= lightColor;
  float alpha = 1.0;
#ifdef ALPHA_FROM_MAP
  alpha = texture(alphaMap, vUv).a;
#else
  if (alphaFunc >= 0) {
    float a = texture(alphaMap, vUv).a;
    if (alphaFunc == 0 ? a <= 0.0 : (alphaFunc == 1 ? a >= 0.5 : a < 0.5)) discard;
  }
#endif
#ifdef DEBUG_NORMALS
  tone = normalize(vNormal) * 0.5 + 0.5;
#endif
  gl_FragColor = vec4(tone, alpha);
#include <md3_scene_fragment>
}
