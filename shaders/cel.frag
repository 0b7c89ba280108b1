precision highp float;

uniform sampler2D ramp;
uniform vec3 lightDirection;
#include <md3_scene_pars_fragment>
#ifdef USE_TEXTURE
uniform sampler2D map;
#endif
#if defined(ALPHA_TEST) || defined(ALPHA_FROM_MAP)
// The shader script's alphaFunc / blendFunc read the texture's alpha, flat colour or not.
uniform sampler2D alphaMap;
uniform int alphaFunc; // 0: GT0, 1: LT128, 2: GE128 (the engine's tests)
#endif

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
#if defined(ALPHA_TEST) || defined(ALPHA_FROM_MAP)
  alpha = texture(alphaMap, vUv).a;
#endif
#ifdef ALPHA_TEST
  if (alphaFunc == 0 ? alpha <= 0.0 : (alphaFunc == 1 ? alpha >= 0.5 : alpha < 0.5)) discard;
  alpha = 1.0;
#endif
#ifdef DEBUG_NORMALS
  tone = normalize(vNormal) * 0.5 + 0.5;
#endif
  gl_FragColor = vec4(tone, alpha);
#include <md3_scene_fragment>
}
