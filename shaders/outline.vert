// Outline edges as screen-space quads (WebGL2 draws no lines wider than 1 px). Each quad is
// one edge of the welded mesh with its two faces; whether it is drawn is decided here, per frame,
// from the same frame texture the surface is animated with: no per-frame CPU work.
precision highp float;
precision highp int;
precision highp isampler2D;

#include <md3_frame_fetch>
#include <md3_animate>

uniform vec2 resolution; // drawing buffer, device pixels
uniform float lineWidth; // device pixels

// The edge (a, b), the third vertex c of its first face and d of its second (-1 on a boundary):
// four fetches per quad corner instead of six for two whole faces.
in ivec4 edgeVertices;
// +1 where the face runs a -> b -> c (resp. b -> a -> d) counter-clockwise, else -1.
in vec2 edgeWinding;
in float edgeCrease;  // 1 where the dihedral angle passes the crease threshold

void main() {
  // The quad corner (three.js's `position`): x 0 at the edge's first end, 1 at its second; y -1
  // or +1 across it.
  vec2 corner = position.xy;
  bool boundary = edgeVertices.w < 0;
  vec3 a = (modelViewMatrix * vec4(md3AnimatedPosition(edgeVertices.x), 1.0)).xyz;
  vec3 b = (modelViewMatrix * vec4(md3AnimatedPosition(edgeVertices.y), 1.0)).xyz;
  vec3 c = (modelViewMatrix * vec4(md3AnimatedPosition(edgeVertices.z), 1.0)).xyz;
  bool frontA = edgeWinding.x * dot(cross(b - a, c - a), -a) > 0.0;
  bool frontB = frontA;
  if (!boundary) {
    vec3 d = (modelViewMatrix * vec4(md3AnimatedPosition(edgeVertices.w), 1.0)).xyz;
    frontB = edgeWinding.y * dot(cross(a - b, d - b), -b) > 0.0;
  }
#ifdef OUTLINE_SILHOUETTE
  // Lake et al.: one face front and one back, plus boundaries and creases.
  bool draw = frontA != frontB || (boundary && frontA) || (edgeCrease > 0.5 && (frontA || frontB));
#else
  // The founding report: every edge of a back-facing polygon; front faces hide all but the rim.
  bool draw = !frontA || !frontB;
#endif
  if (!draw) {
    gl_Position = vec4(0.0, 0.0, 2.0, 1.0); // outside the clip volume: nothing is drawn
    return;
  }
  vec4 c0 = projectionMatrix * vec4(a, 1.0);
  vec4 c1 = projectionMatrix * vec4(b, 1.0);
  vec2 s0 = c0.xy / c0.w * resolution * 0.5;
  vec2 s1 = c1.xy / c1.w * resolution * 0.5;
  vec2 along = s1 - s0;
  along = dot(along, along) > 0.0 ? normalize(along) : vec2(1.0, 0.0);
  vec2 across = vec2(-along.y, along.x);
  vec4 clip = corner.x < 0.5 ? c0 : c1;
  // The quad is twice the line width, centred on the edge: the surface's front faces hide its
  // inner half, leaving lineWidth pixels of rim. Square caps close the joints: no cracks.
  vec2 offset = (across * corner.y + along * (corner.x * 2.0 - 1.0)) * lineWidth;
  clip.xy += offset / (resolution * 0.5) * clip.w;
  gl_Position = clip;
}
