// The end of a fragment shader in the user's scene: tone mapping (TONE_MAPPING, set by three.js
// when the material is `toneMapped` and the renderer maps tones), the output colour space, fog.
#include <tonemapping_fragment>
#include <colorspace_fragment>
#include <fog_fragment>
