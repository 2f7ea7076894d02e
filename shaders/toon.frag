#version 330 core
#include <common>
#include <varyings_fragment>
#include <lighting_pars>
#include <ramp_pars>
uniform vec3 uKd;
uniform sampler2D uDiffuseRamp;
#ifdef HIGHLIGHTS
uniform vec3 uKs;
uniform sampler2D uSpecularRamp;
#endif
#ifdef SILHOUETTES
#include <edge_pars>
#endif
out vec4 fragColor;

void main() {
#include <terms>
    vec3 color = uKd * ramp_at(uDiffuseRamp, diffuseTerm);
#ifdef HIGHLIGHTS
    color += uKs * ramp_at(uSpecularRamp, specTerm);
#endif
#ifdef SILHOUETTES
    color *= edge_factor(viewTerm);
#endif
    fragColor = vec4(clamp(color, 0.0, 1.0), 1.0);
}
