#version 330 core
#include <varyings_fragment>
uniform vec3 uInk;
uniform vec3 uPaper;
#ifndef CHECKER
uniform sampler2D uStrip;
#endif
out vec4 fragColor;

void main() {
#ifdef CHECKER
    float intensity = mod(floor(vUv.x * 8.0) + floor(vUv.y * 8.0), 2.0);
#else
    float intensity = texture(uStrip, vUv).r;
#endif
    fragColor = vec4(mix(uInk, uPaper, intensity), 1.0);
}
