#version 330 core
// The ink colour per fragment: shader = "flat" (the fill-rate floor) and "wireframe" (drawn as lines),
// and the outline passes (inverted hull, crease lines). One body for all of them.
uniform vec3 uInk;
out vec4 fragColor;

void main() {
    fragColor = vec4(uInk, 1.0);
}
