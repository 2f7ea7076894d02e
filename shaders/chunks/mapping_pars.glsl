// Object-space atlas mapping (MAPPING_OBJECT): the atlas is projected along the three object axes at
// uStrokeDensity repeats per unit length (the mesh fits a unit sphere), so strokes keep one world
// scale on any mesh whatever its uv. The projections are blended by sharpened normal weights
// w_i = max(|N_i| - max|N| + MAPPING_BAND, 0) (continuous, so no seam); a projection whose weight is 0
// is not fetched: most fragments pay one fetch. Each projection is rotated 45 degrees so the atlas's
// first (diagonal) hatch runs along an object axis, its s axis: y on the X and Z projections (upright
// strokes on the sides), x on the Y projection. Across X|Z and X|Y borders the strokes of both
// projections continue each other; across Y|Z they cross at 90 degrees: the overlap reads as
// cross-hatching, not as noise.
// With DIRECTION_SURFACE each projection is instead rotated so the strokes follow the mesh's direction
// field (renderer.meshes.directions, the vertex tensor T T^T), in MAPPING_TURNS fixed rotations
// (no swirl), neighbouring rotations blended over a band of MAPPING_TURN_BAND of a step.
uniform float uStrokeDensity;
#define MAPPING_BAND 0.2
#ifdef DIRECTION_SURFACE
#define MAPPING_TURNS 8.0
#define MAPPING_TURN_BAND 0.3
in vec3 vFieldDiagonal;      // T T^T: xx, yy, zz
in vec3 vFieldOffDiagonal;   // T T^T: xy, yz, xz
#endif
vec3 mapWeights;
vec3 mapP, mapDx, mapDy;     // density-scaled object position and its screen derivatives

// plane coordinates (s, t) of projection 0 (X), 1 (Y), 2 (Z): the first hatch runs along s
vec2 plane_st(vec3 p, int axis) {
    return axis == 0 ? p.yz : (axis == 1 ? p.xz : p.yx);
}

// a 45-degree rotation: the atlas's first hatch (level sets of u + v) runs along s
vec2 st_to_uv(vec2 st) {
    return vec2(st.y + st.x, st.y - st.x) * 0.70710678;
}

void set_mapping(vec3 P, vec3 N) {
    mapP = P * uStrokeDensity;
    mapDx = dFdx(mapP);
    mapDy = dFdy(mapP);
    vec3 a = abs(N);
    float top = max(a.x, max(a.y, a.z));
    vec3 w = max(a - (top - MAPPING_BAND), 0.0);
    w *= w;                  // C1 at the band's edge
    mapWeights = w / (w.x + w.y + w.z);
}

// the dominant projection's uv (G-buffer, stroke-window estimate)
vec2 mapping_uv() {
    int axis = mapWeights.x >= max(mapWeights.y, mapWeights.z) ? 0 : (mapWeights.y >= mapWeights.z ? 1 : 2);
    return st_to_uv(plane_st(mapP, axis));
}

#ifdef DIRECTION_SURFACE
// angle of the field in projection ``axis``'s (s, t) plane, in [0, pi)
float field_angle(int axis) {
    vec3 d = vFieldDiagonal, o = vFieldOffDiagonal;
    // (M_ss, M_tt, M_st) of the tensor in the projection's (s, t) axes
    vec3 m = axis == 0 ? vec3(d.y, d.z, o.y) : (axis == 1 ? vec3(d.x, d.z, o.z) : vec3(d.y, d.x, o.x));
    float angle = 0.5 * atan(2.0 * m.z, m.x - m.y + 1e-20);
    return angle < 0.0 ? angle + 3.14159265 : angle;
}

mat2 st_rotation(float turn) {   // rotation of (s, t) by -turn * pi / MAPPING_TURNS (columns)
    float angle = mod(turn, MAPPING_TURNS) * (3.14159265 / MAPPING_TURNS);
    float c = cos(angle), s = sin(angle);
    return mat2(c, -s, s, c);
}
#endif

#ifdef MODE_ARRAY
vec4 fetch_plane(sampler2DArray tex, float layer, int axis) {
    vec2 st = plane_st(mapP, axis), dx = plane_st(mapDx, axis), dy = plane_st(mapDy, axis);
#ifdef DIRECTION_SURFACE
    float q = field_angle(axis) / (3.14159265 / MAPPING_TURNS);
    float k = floor(q);
    float f = smoothstep(0.5 - MAPPING_TURN_BAND, 0.5 + MAPPING_TURN_BAND, q - k);
    vec4 acc = vec4(0.0);
    if (f < 1.0) {
        mat2 R = st_rotation(k);
        acc += (1.0 - f) * textureGrad(tex, vec3(st_to_uv(R * st), layer), st_to_uv(R * dx), st_to_uv(R * dy));
    }
    if (f > 0.0) {
        mat2 R = st_rotation(k + 1.0);
        acc += f * textureGrad(tex, vec3(st_to_uv(R * st), layer), st_to_uv(R * dx), st_to_uv(R * dy));
    }
    return acc;
#else
    return textureGrad(tex, vec3(st_to_uv(st), layer), st_to_uv(dx), st_to_uv(dy));
#endif
}

vec4 mapped_array(sampler2DArray tex, float layer) {
    vec4 acc = vec4(0.0);
    if (mapWeights.x > 0.0) acc += mapWeights.x * fetch_plane(tex, layer, 0);
    if (mapWeights.y > 0.0) acc += mapWeights.y * fetch_plane(tex, layer, 1);
    if (mapWeights.z > 0.0) acc += mapWeights.z * fetch_plane(tex, layer, 2);
    return acc;
}
#endif

#ifdef MODE_THRESHOLD
vec4 fetch_plane_2d(sampler2D tex, int axis) {
    vec2 st = plane_st(mapP, axis), dx = plane_st(mapDx, axis), dy = plane_st(mapDy, axis);
#ifdef DIRECTION_SURFACE
    float q = field_angle(axis) / (3.14159265 / MAPPING_TURNS);
    float k = floor(q);
    float f = smoothstep(0.5 - MAPPING_TURN_BAND, 0.5 + MAPPING_TURN_BAND, q - k);
    vec4 acc = vec4(0.0);
    if (f < 1.0) {
        mat2 R = st_rotation(k);
        acc += (1.0 - f) * textureGrad(tex, st_to_uv(R * st), st_to_uv(R * dx), st_to_uv(R * dy));
    }
    if (f > 0.0) {
        mat2 R = st_rotation(k + 1.0);
        acc += f * textureGrad(tex, st_to_uv(R * st), st_to_uv(R * dx), st_to_uv(R * dy));
    }
    return acc;
#else
    return textureGrad(tex, st_to_uv(st), st_to_uv(dx), st_to_uv(dy));
#endif
}

vec4 mapped_2d(sampler2D tex) {
    vec4 acc = vec4(0.0);
    if (mapWeights.x > 0.0) acc += mapWeights.x * fetch_plane_2d(tex, 0);
    if (mapWeights.y > 0.0) acc += mapWeights.y * fetch_plane_2d(tex, 1);
    if (mapWeights.z > 0.0) acc += mapWeights.z * fetch_plane_2d(tex, 2);
    return acc;
}
#endif
