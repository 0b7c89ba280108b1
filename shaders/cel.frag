precision highp float;

uniform sampler2D ramp;
uniform vec3 lightDirection;
#ifdef USE_TEXTURE
uniform sampler2D map;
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
  // The ramp covers dot in [0, 1]; facing away from the light reads its first texel.
  vec3 tone = texture(ramp, vec2(clamp(shade, 0.0, 1.0), 0.5)).rgb;
#ifdef USE_TEXTURE
  // The ramp is then a grey scale: the texture's own colours, darkened per tone.
  tone *= texture(map, vUv).rgb;
#endif
  gl_FragColor = vec4(tone, 1.0);
  #include <colorspace_fragment>
}
