#version 330 core
// G-buffer-lite for screen-space edges: unit normal (flipped toward the viewer) and eye distance.
#include <common>
in vec3 vPosition;
in vec3 vNormal;
in vec2 vUv;
uniform vec3 uEye;
out vec4 outGeometry;

void main() {
    vec3 geometricNormal = cross(dFdx(vPosition), dFdy(vPosition));
    vec3 toEye = uEye - vPosition;
    vec3 N = safe_normalize(vNormal, safe_normalize(geometricNormal, vec3(0.0, 1.0, 0.0)));
    if (dot(N, toEye) < 0.0) N = -N;
    outGeometry = vec4(N, length(toEye));   // w > 0 marks covered pixels (cleared to 0)
}
