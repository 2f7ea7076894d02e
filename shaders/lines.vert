#version 330 core
// Crease and boundary edges (renderer.gpu.edges.crease_edges) as GL_LINES, widened by lines.geom.
// Each end is lifted towards the eye along its view ray (so its place on screen does not move) by
// uLineLift x its clip w: a fixed number of line half-widths in world units at that depth. A surface
// meeting the edge within the line's half-width h on screen lies at most h * tan(its slope) nearer, so
// the whole quad wins the depth test against both faces of a crease up to atan(lift / half-width) from
// the view plane (concave creases, grazing faces) without z-fighting, while an occluder more than a few
// line widths in front still hides it.
in vec3 in_position;
uniform mat4 uViewProjection;
uniform vec3 uEye;
uniform float uLineLift;   // world units per unit of clip w (renderer.gpu.edges.ExtraPasses.hull)

void main() {
    vec4 clip = uViewProjection * vec4(in_position, 1.0);
    vec3 toEye = uEye - in_position;
    float dist = length(toEye);
    float lift = min(uLineLift * max(clip.w, 0.0), 0.5 * dist);
    vec3 lifted = dist > 0.0 ? in_position + toEye * (lift / dist) : in_position;
    gl_Position = uViewProjection * vec4(lifted, 1.0);
}
