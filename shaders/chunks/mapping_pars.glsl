// Object-space atlas mapping (MAPPING_OBJECT): the atlas is projected along an object axis at
// uStrokeDensity tiles per unit length (the mesh fits a unit sphere), so strokes keep one world scale on
// any mesh whatever its uv. ONE fetch per fragment (on llvmpipe a second trilinear fetch costs ~0.5x
// Phong and skipping it by a branch saves nothing): each fragment takes the projection its normal faces
// most, the choice dithered per object-space cell (MAPPING_CELL tiles) by up to MAPPING_JITTER of |N|,
// so where two projections meet their strokes interleave cell by cell instead of meeting on a line.
// Each projection is rotated 45 degrees so the atlas's first (diagonal) hatch runs along its s axis:
// y on the X and Z projections (upright strokes on the sides), x on the Y projection (top, bottom).
// Across X|Z and X|Y borders the strokes of both projections continue each other; across Y|Z they cross
// at 90 degrees and the interleaved cells read as cross-hatching (three planar projections cannot all
// agree). The fetch uses the implicit derivatives (textureLod or textureGrad cost ~0.2x Phong more on
// llvmpipe): a pixel quad straddling two projections takes a coarser mip level at that one quad.
// With DIRECTION_SURFACE the chosen projection is rotated so the strokes follow the mesh's direction
// field (renderer.meshes.directions, the vertex tensor T T^T), in MAPPING_TURNS fixed rotations (no
// swirl: each is a rigid rotation of the projection), the rotation rounded stochastically per cell.
uniform float uStrokeDensity;
#define MAPPING_JITTER 0.2
#define MAPPING_CELL 0.125
#define MAPPING_TURNS 16.0
#ifdef DIRECTION_SURFACE
in vec3 vFieldDiagonal;      // T T^T: xx, yy, zz
in vec3 vFieldOffDiagonal;   // T T^T: xy, yz, xz
#endif
vec3 mapP;          // density-scaled object position
int mapAxis;        // the projection: 0 X, 1 Y, 2 Z
vec3 mapCellHash;   // per-cell random numbers in [0, 1)

// plane coordinates (s, t) of projection 0 (X), 1 (Y), 2 (Z): the first hatch runs along s
vec2 plane_st(vec3 p, int axis) {
    return axis == 0 ? p.yz : (axis == 1 ? p.xz : p.yx);
}

// a 45-degree rotation: the atlas's first hatch (level sets of u + v) runs along s
vec2 st_to_uv(vec2 st) {
    return vec2(st.y + st.x, st.y - st.x) * 0.70710678;
}

vec3 cell_hash(vec3 cell) {      // spatial hash of an object-space cell -> three numbers in [0, 1)
    uvec3 v = uvec3(ivec3(cell) + 32768) * uvec3(73856093u, 19349663u, 83492791u);
    uint h = v.x ^ v.y ^ v.z;
    h = (h ^ (h >> 13u)) * 1274126177u;
    return vec3(uvec3(h, h >> 10u, h >> 20u) & 1023u) / 1024.0;
}

void set_mapping(vec3 P, vec3 N) {
    mapP = P * uStrokeDensity;
    mapCellHash = cell_hash(floor(mapP / MAPPING_CELL));
    vec3 a = abs(N) + MAPPING_JITTER * (mapCellHash - 0.5);
    mapAxis = a.x >= max(a.y, a.z) ? 0 : (a.y >= a.z ? 1 : 2);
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
#endif

// the chosen projection's atlas coordinates (also the G-buffer's uv)
vec2 mapping_uv() {
    vec2 st = plane_st(mapP, mapAxis);
#ifdef DIRECTION_SURFACE
    float turn = floor(field_angle(mapAxis) / (3.14159265 / MAPPING_TURNS) + mapCellHash.z);
    float angle = turn * (3.14159265 / MAPPING_TURNS);
    float c = cos(angle), s = sin(angle);
    st = mat2(c, -s, s, c) * st;         // rotation by -angle: the field's direction onto s
#endif
    return st_to_uv(st);
}

#ifdef MODE_ARRAY
vec4 mapped_array(sampler2DArray tex, float layer) {
    return texture(tex, vec3(mapping_uv(), layer));
}
#endif

#ifdef MODE_THRESHOLD
vec4 mapped_2d(sampler2D tex) {
    return texture(tex, mapping_uv());
}
#endif
