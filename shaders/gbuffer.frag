#version 330 core
#include <common>
#include <varyings_fragment>
#include <lighting_pars>
layout(location = 0) out vec4 outPosition;   // xyz world, w = 1 where covered
layout(location = 1) out vec4 outNormal;     // final N (normalized, flipped toward the viewer)
layout(location = 2) out vec4 outTerms;      // uv (x uv_scale), lighting, specTerm

void main() {
#include <terms>
    outPosition = vec4(vPosition, 1.0);
    outNormal = vec4(s.N, 0.0);
#ifdef HIGHLIGHTS
    outTerms = vec4(vUv, lighting, specTerm);
#else
    outTerms = vec4(vUv, lighting, 0.0);
#endif
}
