// Outline edges as screen-space capsules (WebGL2 draws no lines wider than 1 px). Each quad is
// one edge of the welded mesh with its two faces; whether it is drawn is decided here, per frame,
// from the same frame texture the surface is animated with: no per-frame CPU work. The quad
// covers the edge's capsule (every point within the line width of the segment) plus a pixel for
// antialiasing; the fragment shader keeps the capsule, with coverage from the distance to the
// segment, so segments meet in round joins and end in round caps: no gaps, no spikes.
precision highp float;
precision highp int;
precision highp isampler2D;

#include <md3_frame_fetch>
#include <md3_animate>

uniform vec4 viewport;    // the viewport drawn into: x, y, width, height in device pixels (zw used)
uniform float lineWidth;  // device pixels: how far the line reaches outside the silhouette
// Which edge classes are inked, bits: 1 back-face edges, 2 silhouettes, 4 creases, 8 boundaries.
uniform int edgeClasses;
uniform bool doubleSided; // the surface is drawn from both sides: its boundary always shows
// Width falloff: at the view depth depthRange.x the line is lineWidth, at depthRange.y
// lineWidth / depthRatio; edges shorter on screen than lengthTaper device pixels get thinner.
uniform vec2 depthRange;
uniform float depthRatio;
uniform float lengthTaper;
uniform float overshoot;  // pencil: each end runs on by up to this many line widths (seeded)
uniform float seed;

// The edge (a, b), the third vertex c of its first face and d of its second (-1 on a boundary):
// four fetches per quad corner instead of six for two whole faces.
in ivec4 edgeVertices;
// +1 where the face runs a -> b -> c (resp. b -> a -> d) counter-clockwise, else -1.
in vec2 edgeWinding;
in float edgeCrease;  // 1 where the dihedral angle passes the crease threshold

// Where the fragment is against the segment, in device pixels: x along it from its first end,
// y across it. The quad's corners at one end share a w, so y is exact; x is off by the
// perspective between the ends, a fraction of a pixel on a model (exact at the ends).
out vec2 vLocal;
// The segment's length in pixels, and each end's radius.
flat out float vLength;
flat out vec2 vRadius;
flat out int vEdge;
#ifdef OUTLINE_PENCIL
// Pencil: distance along the edge in model units (perspective-correct: strokes stay on the
// model). Ink has no use for it: one varying less to interpolate per fragment.
out float vAlong;
#endif

float md3Hash(float n) {
  return fract(sin(n * 12.9898 + seed * 78.233) * 43758.5453);
}

void main() {
  // The quad corner (three.js's `position`): x 0 at the edge's first end, 1 at its second; y -1
  // or +1 across it.
  vec2 corner = position.xy;
  int edge = gl_VertexID / 4;
  vEdge = edge;
  bool boundary = edgeVertices.w < 0;
  vec3 ma = md3AnimatedPosition(edgeVertices.x);
  vec3 mb = md3AnimatedPosition(edgeVertices.y);
  vec3 a = (modelViewMatrix * vec4(ma, 1.0)).xyz;
  vec3 b = (modelViewMatrix * vec4(mb, 1.0)).xyz;
  vec3 c = (modelViewMatrix * vec4(md3AnimatedPosition(edgeVertices.z), 1.0)).xyz;
  bool frontA = edgeWinding.x * dot(cross(b - a, c - a), -a) > 0.0;
  bool frontB = frontA;
  if (!boundary) {
    vec3 d = (modelViewMatrix * vec4(md3AnimatedPosition(edgeVertices.w), 1.0)).xyz;
    frontB = edgeWinding.y * dot(cross(a - b, d - b), -b) > 0.0;
  }
  // The founding report: every edge of a back-facing polygon (front faces hide all but the rim).
  bool backface = !frontA || !frontB;
  // Lake et al.: one face front and one back.
  bool silhouette = !boundary && frontA != frontB;
  bool crease = edgeCrease > 0.5 && (frontA || frontB);
  // The border of an open surface: a wing, a cape, a flap has no back face behind it.
  bool border = boundary && (frontA || doubleSided);
  bool draw = ((edgeClasses & 1) != 0 && backface) || ((edgeClasses & 2) != 0 && silhouette) ||
    ((edgeClasses & 4) != 0 && crease) || ((edgeClasses & 8) != 0 && border);
  vec4 c0 = projectionMatrix * vec4(a, 1.0);
  vec4 c1 = projectionMatrix * vec4(b, 1.0);
  // An edge reaching behind the eye has no screen segment: left out.
  if (!draw || c0.w <= 0.0 || c1.w <= 0.0) {
    gl_Position = vec4(0.0, 0.0, 2.0, 1.0); // outside the clip volume: nothing is drawn
    return;
  }
  vec2 half_ = viewport.zw * 0.5;
  vec2 s0 = c0.xy / c0.w * half_;
  vec2 s1 = c1.xy / c1.w * half_;
  vec2 along = s1 - s0;
  float length_ = length(along);
  along = length_ > 0.0 ? along / length_ : vec2(1.0, 0.0);
  vec2 across = vec2(-along.y, along.x);

  float r0 = lineWidth;
  float r1 = lineWidth;
  if (depthRatio != 1.0) {
    float span = max(depthRange.y - depthRange.x, 1e-6);
    r0 *= mix(1.0, 1.0 / depthRatio, clamp((-a.z - depthRange.x) / span, 0.0, 1.0));
    r1 *= mix(1.0, 1.0 / depthRatio, clamp((-b.z - depthRange.x) / span, 0.0, 1.0));
  }
  if (lengthTaper > 0.0) {
    float k = clamp(length_ / lengthTaper, 0.25, 1.0);
    r0 *= k;
    r1 *= k;
  }
  float run0 = 0.0;
  float run1 = 0.0;
#ifdef OUTLINE_PENCIL
  // Pencil: the ends run on by a seeded amount, the same every frame.
  run0 = overshoot * lineWidth * md3Hash(float(edge) * 2.0);
  run1 = overshoot * lineWidth * md3Hash(float(edge) * 2.0 + 1.0);
#endif
  vLength = run0 + length_ + run1;
  vRadius = vec2(r0, r1);
#ifdef OUTLINE_PENCIL
  float objectLength = length(mb - ma);
#endif

  // The quad: the segment lengthened by the larger radius at each end and as wide, plus the
  // antialiased border: coverage ends half a pixel out (a hairline is 1.25 px, outline.frag),
  // so a fragment beyond that would only be discarded. Every fragment costs in a CPU
  // rasteriser, the depth-hidden ones too (SwiftShader shades before the depth test).
  float reach = max(max(r0, r1), 1.25) + 0.5;
  vec4 clip = corner.x < 0.5 ? c0 : c1;
  float ends = corner.x < 0.5 ? -(run0 + reach) : run1 + reach;
  vec2 offset = across * corner.y * reach + along * ends;
  clip.xy += offset / half_ * clip.w;
  vLocal = vec2((corner.x < 0.5 ? 0.0 : length_) + ends + run0, corner.y * reach);
#ifdef OUTLINE_PENCIL
  // Along the edge in model units, extrapolated over the caps.
  float t = length_ > 0.0 ? (corner.x * length_ + ends) / length_ : corner.x;
  vAlong = t * objectLength;
#endif
  gl_Position = clip;
}
