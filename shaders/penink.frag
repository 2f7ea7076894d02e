#version 330 core
#include <common>
#include <varyings_fragment>
#include <lighting_pars>
#ifdef MODE_ARRAY
#include <tone_array_pars>
#endif
#ifdef MODE_SEED
#include <tone_seed_pars>
#endif
#ifdef MODE_THRESHOLD
#include <threshold_pars>
#endif
#if defined MAPPING_OBJECT || defined MAPPING_SEAMLESS
#include <mapping_pars>
#elif defined DIRECTION_SURFACE || defined DIRECTION_SCREEN
#include <direction_pars>
#endif
#ifdef SILHOUETTES
#include <edge_pars>
#endif
uniform vec3 uInk;
uniform vec3 uPaper;
out vec4 fragColor;

void main() {
#include <terms>
#ifdef MAPPING_OBJECT
    set_mapping(vPosition, safe_normalize(vNormal, vec3(0.0, 1.0, 0.0)));
#elif defined DIRECTION_SURFACE || defined DIRECTION_SCREEN
    set_direction(vPosition, safe_normalize(vNormal, vec3(0.0, 1.0, 0.0)), vUv);
#endif
#ifdef MODE_ARRAY
#include <tone_array>
#endif
#ifdef MODE_THRESHOLD
#include <threshold>
#endif
#ifdef MODE_SEED
#include <tone_seed>
#endif
    vec3 color = mix(uInk, uPaper, intensity);
#ifdef SILHOUETTES
    color *= edge_factor(viewTerm);
#endif
    fragColor = vec4(color, 1.0);
}
