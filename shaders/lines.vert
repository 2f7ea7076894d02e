#version 330 core
// Crease and boundary edges (renderer.gpu.edges.crease_edges) as GL_LINES, widened by lines.geom.
in vec3 in_position;
uniform mat4 uViewProjection;

void main() {
    gl_Position = uViewProjection * vec4(in_position, 1.0);
}
