#version 330 core
// Fill-rate floor for the benchmark: the same vertex stage (mesh.vert), a constant colour per fragment.
uniform vec3 uInk;
out vec4 fragColor;

void main() {
    fragColor = vec4(uInk, 1.0);
}
