#version 330 core
// Outline passes (hull, crease lines): the ink colour.
uniform vec3 uInk;
out vec4 fragColor;

void main() {
    fragColor = vec4(uInk, 1.0);
}
