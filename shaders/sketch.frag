// Pencil strokes from a texture array, one layer per bucket (0 darkest). Bucket k covers
// s in [t_k, t_k+1): the GPU variant picks it per fragment from the interpolated s, the CPU
// variant draws each bucket's cut triangles with SKETCH_CPU and the bucket as a uniform.
precision highp float;
precision highp int;
precision highp sampler2DArray;

#define SKETCH_MAX_THRESHOLDS 7

uniform sampler2DArray sketchStrokes;
uniform int sketchBuckets;
uniform float sketchThresholds[SKETCH_MAX_THRESHOLDS];
// Texture coordinates per unit of the mapping: per uv unit, per device pixel or per model unit.
uniform float sketchFrequency;
// Width of the blend band around each boundary, in units of s (SKETCH_BLEND).
uniform float sketchBlend;
#ifdef SKETCH_CPU
uniform int sketchBucket;
#endif
#include <md3_scene_pars_fragment>

in vec2 vUv;
in float vShade;
in vec3 vObject;

int sketchBucketOf(float s) {
  int k = 0;
  for (int j = 0; j < SKETCH_MAX_THRESHOLDS; j++) {
    if (j < sketchBuckets - 1 && s >= sketchThresholds[j]) k = j + 1;
  }
  return k;
}

vec2 sketchCoord() {
#if defined(SKETCH_MAP_SCREEN)
  // Lake et al.'s choice: viewport x, y (the "shower door" look in motion).
  return gl_FragCoord.xy * sketchFrequency;
#elif defined(SKETCH_MAP_OBJECT)
  // Model coordinates projected along the face's dominant axis: strokes keep their size on
  // the model whatever its uv layout.
  vec3 n = abs(cross(dFdx(vObject), dFdy(vObject)));
  vec2 p = n.x >= n.y && n.x >= n.z ? vObject.zy : (n.y >= n.z ? vObject.xz : vObject.xy);
  return p * sketchFrequency;
#else
  return vUv * sketchFrequency;
#endif
}

vec3 sketchStroke(vec2 st, int k) {
  return texture(sketchStrokes, vec3(st, float(k))).rgb;
}

void main() {
  float s = vShade;
#ifdef SKETCH_CPU
  int k = sketchBucket;
#else
  int k = sketchBucketOf(s);
#endif
  // In a shadow of the scene: the darkest bucket.
  if (md3Lit() < 0.5) {
    k = 0;
    s = -1.0;
  }
  vec2 st = sketchCoord();
  vec3 color = sketchStroke(st, k);
#ifdef SKETCH_BLEND
  // Tonal-art-map style: across a band around each boundary, mix the two neighbouring tones by
  // s, so a tone changes gradually instead of popping when the light or the model moves. The
  // weight is the same on both sides of a boundary, so the tone is continuous across it.
  float h = 0.5 * sketchBlend;
  if (k > 0) {
    float t = sketchThresholds[k - 1];
    float w = smoothstep(t - h, t + h, s);
    if (w < 1.0) color = mix(sketchStroke(st, k - 1), color, w);
  }
  if (k < sketchBuckets - 1) {
    float t = sketchThresholds[k];
    float w = smoothstep(t - h, t + h, s);
    if (w > 0.0) color = mix(color, sketchStroke(st, k + 1), w);
  }
#endif
#ifdef SKETCH_DEBUG_BUCKETS
  // Each bucket in a flat colour of its own: the boundaries alone, for checks and tuning.
  const vec3 palette[8] = vec3[8](vec3(0.9, 0.1, 0.1), vec3(0.1, 0.8, 0.1), vec3(0.1, 0.2, 0.9),
    vec3(0.9, 0.9, 0.1), vec3(0.9, 0.1, 0.9), vec3(0.1, 0.9, 0.9), vec3(1.0, 0.5, 0.0),
    vec3(0.5, 0.0, 1.0));
  color = palette[k];
#endif
  gl_FragColor = vec4(color * lightColor, 1.0);
#include <md3_scene_fragment>
}
