#version 330 core
// Edge anti-aliasing (aa = "edge"): mesh positions for the feature-edge pass (aa_edge.geom).
in vec3 in_position;
uniform mat4 uViewProjection;

void main() {
    gl_Position = uViewProjection * vec4(in_position, 1.0);
}
