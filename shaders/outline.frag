// The capsule of outline.vert's segment: coverage from the distance to the segment, so the line
// is lineWidth pixels from the edge with a one-pixel antialiased border, and segments meet in
// round joins. Pencil style: a seeded stroke texture along the edge in model units, with a
// wobble, the same from frame to frame.
precision highp float;
precision highp int;

uniform vec3 lineColor;
// OUTLINE_PENCIL: pencil strokes; OUTLINE_ID: the ID pass of the SVG export, the edge's number
// + idBase + 1 as 24-bit RGB, no blending. Defines, not uniforms: a CPU rasteriser (SwiftShader)
// runs both sides of a branch on a uniform.
uniform float seed;
uniform float pencilScale; // stroke texture repeats per model unit
uniform int idBase;

in vec2 vLocal;
flat in float vLength;
flat in vec2 vRadius;
flat in int vEdge;
#ifdef OUTLINE_PENCIL
in float vAlong;
#endif

float outlineHash(vec2 p) {
  return fract(sin(dot(p, vec2(127.1, 311.7)) + seed * 17.17) * 43758.5453);
}

// Smooth 1D value noise along the edge.
float outlineNoise(float x, float row) {
  float i = floor(x);
  float f = x - i;
  f = f * f * (3.0 - 2.0 * f);
  return mix(outlineHash(vec2(i, row)), outlineHash(vec2(i + 1.0, row)), f);
}

void main() {
  // The nearest point of the segment, and the distance to it.
  float along = clamp(vLocal.x, 0.0, vLength);
  float t = vLength > 0.0 ? along / vLength : 0.0;
  // A hairline is drawn 1.25 device pixels wide: thinner, a slanted line breaks between rows.
  float radius = max(mix(vRadius.x, vRadius.y, t), 1.25);
  float distance_ = length(vec2(vLocal.x - along, vLocal.y));
  float coverage;
#if defined(OUTLINE_PENCIL) && !defined(OUTLINE_ID)
  {
    // Three strokes side by side, each wobbling and fading on its own, grain across them.
    float across = vLocal.y / radius; // -1..1 inside the line
    float u = vAlong * pencilScale + float(vEdge) * 7.31;
    coverage = 0.0;
    for (int k = 0; k < 3; k++) {
      float row = float(k) + 1.0;
      float centre = (float(k) - 1.0) * 0.45 + (outlineNoise(u * 0.7, row) - 0.5) * 0.5;
      float width = 0.22 + 0.18 * outlineNoise(u * 1.3, row + 10.0);
      float stroke = clamp((width - abs(across - centre)) * radius + 0.5, 0.0, 1.0);
      float pressure = smoothstep(0.15, 0.6, outlineNoise(u * 0.45, row + 20.0));
      coverage = max(coverage, stroke * mix(0.35, 1.0, pressure));
    }
    float grain = outlineHash(floor(vec2(u * 12.0, across * 4.0)));
    coverage *= mix(0.7, 1.0, grain);
    // Inside the capsule only (its round ends included).
    coverage *= clamp(radius + 0.5 - distance_, 0.0, 1.0);
  }
#else
  coverage = clamp(radius + 0.5 - distance_, 0.0, 1.0);
#endif
#ifdef OUTLINE_ID
  if (coverage < 0.5) discard;
  int id = idBase + vEdge + 1;
  gl_FragColor = vec4(float(id & 255), float((id >> 8) & 255), float((id >> 16) & 255), 255.0) / 255.0;
  return;
#endif
  if (coverage <= 0.0) discard;
  // lineColor is in the output's colour space already (OutlineMesh.onBeforeRender).
  gl_FragColor = vec4(lineColor, coverage);
}
