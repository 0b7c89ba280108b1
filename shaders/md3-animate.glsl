// Two frames and a blend, fetched by gl_VertexID from the frame texture (frame-fetch.glsl):
// playing an animation costs three uniforms a frame, whatever the frame count.
uniform int md3FrameA;
uniform int md3FrameB;
uniform float md3Lerp;

// Position of a vertex between the two frames, three.js axes (Y up).
vec3 md3AnimatedPosition(int vertex) {
  return md3ToYUp(mix(md3Position(md3FrameA, vertex), md3Position(md3FrameB, vertex), md3Lerp));
}

// Normal between the two frames, renormalised (as the engine does), three.js axes.
vec3 md3AnimatedNormal(int vertex) {
  vec3 a = md3Normal(md3FrameA, vertex);
  vec3 b = md3Normal(md3FrameB, vertex);
  return md3ToYUp(normalize(mix(a, b, md3Lerp)));
}

// Position and normal between the two frames, each frame's texel fetched once (two fetches, not
// four as md3AnimatedPosition and md3AnimatedNormal apart).
void md3AnimatedVertex(int vertex, out vec3 position, out vec3 normal) {
  vec3 pa;
  vec3 na;
  vec3 pb;
  vec3 nb;
  md3Vertex(md3FrameA, vertex, pa, na);
  md3Vertex(md3FrameB, vertex, pb, nb);
  position = md3ToYUp(mix(pa, pb, md3Lerp));
  normal = md3ToYUp(normalize(mix(na, nb, md3Lerp)));
}
