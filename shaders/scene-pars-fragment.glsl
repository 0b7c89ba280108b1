// The three.js chunks a fragment shader needs for the user's scene: fog, and the shadow mask of
// the scene's shadow-casting lights (MD3_RECEIVE_SHADOW, the material's `lights` on).
#include <fog_pars_fragment>
#ifdef MD3_RECEIVE_SHADOW
#include <common>
#include <packing>
#include <bsdfs>
#include <lights_pars_begin>
#include <shadowmap_pars_fragment>
#include <shadowmask_pars_fragment>
#endif
// The light's colour times its intensity (white without a scene light): tints every tone.
uniform vec3 lightColor;

// 0 where a shadow falls on the fragment, 1 where none does (hard, as the ramp's tones).
float md3Lit() {
#if defined(MD3_RECEIVE_SHADOW) && defined(USE_SHADOWMAP)
  return step(0.5, getShadowMask());
#else
  return 1.0;
#endif
}
