#version 330 core
// shader = "flat": the same vertex stage (mesh.vert), the ink colour per fragment: the fill-rate floor.
uniform vec3 uInk;
out vec4 fragColor;

void main() {
    fragColor = vec4(uInk, 1.0);
}
