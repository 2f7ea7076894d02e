#version 330 core
// Gooch et al. 1998 cool-to-warm shading: k_cool = cool + alpha Kd, k_warm = warm + beta Kd,
// color = mix(k_cool, k_warm, (1 + N.L) / 2) (+ Ks specTerm), times the edge ramp. Per fragment.
#include <common>
#include <varyings_fragment>
#include <lighting_pars>
uniform vec3 uKd;
uniform vec3 uCool;
uniform vec3 uWarm;
uniform float uAlpha;
uniform float uBeta;
#ifdef HIGHLIGHTS
uniform vec3 uKs;
#endif
#ifdef SILHOUETTES
#include <edge_pars>
#endif
out vec4 fragColor;

void main() {
#include <terms>
    vec3 kCool = uCool + uAlpha * uKd;
    vec3 kWarm = uWarm + uBeta * uKd;
    float warmth = 0.5 * (1.0 + clamp(s.NdotL, -1.0, 1.0));
    vec3 color = mix(kCool, kWarm, warmth);
#ifdef HIGHLIGHTS
    color += uKs * specTerm;
#endif
    color = clamp(color, 0.0, 1.0);
#ifdef SILHOUETTES
    color *= edge_factor(viewTerm);
#endif
    fragColor = vec4(color, 1.0);
}
