// MD3 vertex animation from an RGBA16I texture packed by src/three/frame-texture.ts (packFrames):
// one texel per vertex per frame, texel index i = frame * md3NumVerts + vertex at
// (i % width, i / width), width from textureSize. xyz: the file's int16 position (1/64 units);
// w: the lat/lng normal code's uint16 bits. With indexed geometry gl_VertexID is the surface's
// vertex index: md3Position(frame, gl_VertexID).

uniform highp isampler2D md3Frames;
uniform int md3NumVerts;

ivec4 md3Texel(int frame, int vertex) {
  int i = frame * md3NumVerts + vertex;
  int width = textureSize(md3Frames, 0).x;
  return texelFetch(md3Frames, ivec2(i % width, i / width), 0);
}

// The engine's sine table (renderergl1 tr.sinTable): 1024 entries a 1/1023 turn apart.
float md3TableSin(int a) {
  return sin(float(a & 1023) * (6.283185307179586 / 1023.0));
}

// Position in file units and axes (Z up).
vec3 md3Position(int frame, int vertex) {
  return vec3(md3Texel(frame, vertex).xyz) * (1.0 / 64.0);
}

// A texel's normal (its w, the lat/lng code) as the engine decodes it (within 0.4% of unit
// length: normalise before lighting).
vec3 md3DecodeNormal(ivec4 texel) {
  int code = texel.w & 0xffff;
  int lat = (code >> 8) * 4;
  int lng = (code & 0xff) * 4;
  float sinLng = md3TableSin(lng);
  return vec3(md3TableSin(lat + 256) * sinLng, md3TableSin(lat) * sinLng, md3TableSin(lng + 256));
}

vec3 md3Normal(int frame, int vertex) {
  return md3DecodeNormal(md3Texel(frame, vertex));
}

// Quake (X forward, Y left, Z up) to three.js (Y up): three = (q.y, q.z, q.x), as coords.ts.
vec3 md3ToYUp(vec3 q) {
  return q.yzx;
}

// A whole vertex of a frame, the texel fetched once: position in file units, normal as
// md3Normal decodes it.
void md3Vertex(int frame, int vertex, out vec3 position, out vec3 normal) {
  ivec4 texel = md3Texel(frame, vertex);
  position = vec3(texel.xyz) * (1.0 / 64.0);
  normal = md3DecodeNormal(texel);
}
