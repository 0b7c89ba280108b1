// What the user's scene adds to a vertex shader (scene-pars-vertex.glsl declares it): the fog's
// depth, and the shadow map coordinates of a surface that receives shadows. Needs `position`
// (the animated position, model space) and `mvPosition`.
#ifdef USE_FOG
  vFogDepth = -mvPosition.z;
#endif
#ifdef MD3_RECEIVE_SHADOW
  vec3 transformed = position;
  vec4 worldPosition = modelMatrix * vec4(transformed, 1.0);
  #include <shadowmap_vertex>
#endif
