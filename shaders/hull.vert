#version 330 core
// Inverted hull: the mesh pushed along its normals by a width in pixels at the vertex's depth;
// drawn with front faces culled, its back faces show around the silhouette.
in vec3 in_position;
in vec3 in_normal;
uniform mat4 uViewProjection;
uniform float uOutlineWorld;   // world units per pixel at clip w = 1, times the width in pixels

void main() {
    vec4 clip = uViewProjection * vec4(in_position, 1.0);
    vec3 n = dot(in_normal, in_normal) > 1e-24 ? normalize(in_normal) : vec3(0.0);
    gl_Position = uViewProjection * vec4(in_position + n * uOutlineWorld * max(clip.w, 0.0), 1.0);
}
