#version 330 core
#include <common>
#include <varyings_fragment>
#include <lighting_pars>
#if defined MAPPING_OBJECT || defined MAPPING_SEAMLESS
#include <mapping_pars>
#endif
layout(location = 0) out vec4 outPosition;   // xyz world, w = 1 where covered
layout(location = 1) out vec4 outNormal;     // final N (normalized, flipped toward the viewer)
layout(location = 2) out vec4 outTerms;      // uv (x uv_scale), lighting, specTerm

void main() {
#include <terms>
    outPosition = vec4(vPosition, 1.0);
    outNormal = vec4(s.N, 0.0);
#ifdef MAPPING_OBJECT
    set_mapping(vPosition, safe_normalize(vNormal, vec3(0.0, 1.0, 0.0)));
    vec2 terms_uv = mapping_uv();    // the dominant projection's atlas coordinates
#else
    vec2 terms_uv = vUv;
#endif
#ifdef HIGHLIGHTS
    outTerms = vec4(terms_uv, lighting, specTerm);
#else
    outTerms = vec4(terms_uv, lighting, 0.0);
#endif
}
