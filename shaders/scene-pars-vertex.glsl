// The three.js chunks a vertex shader needs for the user's scene: fog (USE_FOG, set by three.js
// when the material has `fog` and the scene a fog) and shadow map coordinates
// (MD3_RECEIVE_SHADOW, with USE_SHADOWMAP set by three.js when the renderer draws shadows).
#include <fog_pars_vertex>
#ifdef MD3_RECEIVE_SHADOW
#include <common>
#include <shadowmap_pars_vertex>
#endif
