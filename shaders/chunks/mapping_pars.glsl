// Object-space atlas mapping (MAPPING_OBJECT): the atlas is projected along object axes at
// uStrokeDensity tiles per unit length (the mesh fits a unit sphere), so strokes keep one world scale on
// any mesh whatever its uv.
//
// Stroke orientation (uMappingTurn = 1, an atlas whose first hatch is diagonal: the generated
// cross-hatching): every projection is turned so its first hatch runs along the level sets of the
// object's height y, i.e. along N x Y, a field that is continuous on the whole surface but at the
// points where N is vertical:
//   X and Z projections, (s, t) = (z, y) and (x, y): the level sets of t = y, the same lines in both
//     (X|Z borders continue exactly);
//   Y projection (tops and bottoms), (s, t) = (x, z) rotated so s runs along (-N.z, N.x), the ring
//     direction, in MAPPING_TURNS fixed rotations around the circle (no swirl: each is a rigid rotation
//     of the plane), the rotation rounded stochastically per object-space cell (MAPPING_CELL tiles);
//     within RING_FALLBACK (in |N.x| + |N.z|) of vertical (a flat top) it falls back to none.
// So the strokes of neighbouring projections run the same way wherever they meet. The 45-degree turn
// (st_to_uv) puts the atlas's diagonal first hatch on s. uMappingTurn = 0 (an atlas whose style is not
// in hatchgen.names.DIAGONAL_HATCH_STYLES: bricks, stipple, hand-drawn sets): the atlas keeps its drawn
// orientation, u along s and v along t (upright on the sides), and the Y projection is not rotated.
// MAPPING_AXES ([style].stroke_orientation = "axes", the earlier default): planes (y, z), (x, z), (y, x)
// unrotated: upright strokes on the sides, along x on tops; X|Y borders continue, Y|Z cross at 90 degrees.
// MAPPING_DRAWN ([style].stroke_orientation = "drawn"): the atlas as drawn on every projection, no turn and
// no rotation, so the atlas's texel grid lies along the projection's axes; on the sides s is mirrored by
// the side faced, (s, t) = (sign(N.x) z, y) and (-sign(N.z) x, y), so the atlas keeps one handedness seen
// from outside and a diagonal hatch meets its X | Z neighbour at the same angle where the normal is
// horizontal. Steadier under a turntable than the level sets (README, "At the project's flicker step":
// the turned atlas and the rotated cells shimmer), but the hatch crosses where a top meets a side.
// Its mip level is isotropic (mesh.vert: GRAZING_LEVELS 0).
//
// One fetch per fragment (on llvmpipe a second trilinear fetch costs ~0.3x Phong, and a branch skipping
// it where its weight is 0 saves nothing): each fragment takes the projection its normal faces most, the
// choice dithered per cell by up to MAPPING_JITTER of |N|, so where two projections meet their strokes
// (running the same way) interleave cell by cell instead of meeting on a line.
// Mip level (MAPPING_LEVEL, [style].mapping_level = "depth", array mode, trilinear; "screen" and the
// anisotropic filters keep the GPU's level): the level comes from the vertex stage (shaders/mesh.vert),
// not from the screen derivatives of the atlas coordinate: log2 of the texels per pixel where the
// surface faces the camera (from the depth alone), raised by the foreshortening only where it exceeds
// GRAZING_LEVELS levels (N.V < 1/4), i.e. about max(facing level, GPU level - 2). The GPU's level
// follows the larger screen derivative, so under a turntable it moves with the view angle at every
// surface point (mean 0.4-0.8 levels a frame at 15 degrees, against 0.17 on the teapot's authored uv)
// and the blend of two differently drawn stroke levels changes on the surface: that was the dominant
// share of the motion-compensated flicker (README, "Flicker"; a fixed level removed it, the cell dither
// and the quads straddling a projection or rotation step changed it by 2-4 %). The level is read from
// the draw's two atlas levels (renderer.gpu.bindings.mapping_levels), each a texture without mips:
// on llvmpipe textureLod, textureGrad and a bias all take the per-element mip path (+0.1-0.2x Phong),
// two bilinear fetches of mip-less textures cost about one trilinear fetch.
// With DIRECTION_SURFACE every projection (planes (y, z), (x, z), (y, x)) is rotated so the strokes
// follow the mesh's direction field (renderer.meshes.directions, the vertex tensor T T^T), in 16
// uniform orientations, rounded stochastically per cell. The vertex stage passes the field as the three
// projections' doubled-angle vectors (M_ss - M_tt, 2 M_st), linear in T T^T, so interpolating them is
// interpolating the tensor: 5 floats (shaders/mesh.vert: vFieldDifference, vFieldCross). The turn is found
// in the octant of the doubled angle (a polynomial angle instead of atan) and its direction is one of
// three constants mirrored back (no cos / sin): teapot 1024², x Phong, interleaved runs: 0.05-0.08
// cheaper than the Taylor series of the whole turn (which was 0.07-0.1 cheaper than atan, cos and sin).
//
// MAPPING_SEAMLESS ([style].mapping = "seamless", the default): no projection; the atlas coordinates are the
// mesh's seamless uv (renderer.meshes.seamless: two stripe patterns along the height's level sets and
// around tubes, whole tiles across every edge, computed once per mesh), so nothing here is chosen per
// fragment. Its level (MAPPING_LEVEL) is isotropic and biased coarser (shaders/mesh.vert); where the tone
// is dark (mapDarkness, set by the tone chunk, from DARK_TONE_LO to DARK_TONE_HI) the level comes down
// by vMappingDarkShift, so the crossing hatches of the dark tones stay apart.
uniform float uStrokeDensity;
uniform float uMappingTurn;
#define MAPPING_JITTER 0.2
#define MAPPING_CELL 0.125
#define MAPPING_TURNS 32.0
#define RING_FALLBACK 0.15
#ifdef MAPPING_SEAMLESS
float mapDarkness = 0.0;     // 1 - lighting, set by the tone chunk before mapped_array()
#define DARK_TONE_LO 0.6
#define DARK_TONE_HI 0.8
#ifdef MAPPING_LEVEL
in float vMappingDarkShift;
#endif
#endif
#ifdef MAPPING_LEVEL
in float vMappingLevel;      // the fragment's mip level, from the vertex stage (shaders/mesh.vert)
uniform sampler2DArray uAtlasFine;     // the draw's two atlas levels, each without mips (bilinear)
uniform sampler2DArray uAtlasCoarse;
uniform float uMappingLevelBase;       // uAtlasFine's level (renderer.gpu.bindings.mapping_levels)
#endif
#ifdef DIRECTION_SURFACE
in vec2 vFieldDifference;    // T T^T: yy - zz, xx - zz
in vec3 vFieldCross;         // T T^T: 2 yz, 2 xz, 2 xy
#endif
vec3 mapP;          // density-scaled object position
vec3 mapN;          // the unit normal
int mapAxis;        // the projection: 0 X, 1 Y, 2 Z
vec3 mapCellHash;   // per-cell random numbers in [0, 1)

// plane coordinates (s, t) of projection 0 (X), 1 (Y), 2 (Z): the first hatch runs along s
vec2 plane_st(vec3 p, int axis) {
#if defined DIRECTION_SURFACE || defined MAPPING_AXES
    return axis == 0 ? p.yz : (axis == 1 ? p.xz : p.yx);     // surface: the field turns them anyway
#elif defined MAPPING_DRAWN
    return axis == 0 ? vec2(mapN.x < 0.0 ? -p.z : p.z, p.y)
                     : (axis == 1 ? p.xz : vec2(mapN.z < 0.0 ? p.x : -p.x, p.y));
#else
    return axis == 0 ? p.zy : (axis == 1 ? p.xz : p.xy);
#endif
}

// the 45-degree turn (uMappingTurn = 1): the atlas's first hatch (level sets of u + v) runs along s
vec2 st_to_uv(vec2 st) {
#ifdef MAPPING_DRAWN
    return st;
#else
    return uMappingTurn > 0.5 ? vec2(st.y + st.x, st.y - st.x) * 0.70710678 : st;
#endif
}

vec3 cell_hash(vec3 cell) {      // spatial hash of an object-space cell -> three numbers in [0, 1)
    uvec3 v = uvec3(ivec3(cell) + 32768) * uvec3(73856093u, 19349663u, 83492791u);
    uint h = v.x ^ v.y ^ v.z;
    h = (h ^ (h >> 13u)) * 1274126177u;
    return vec3(uvec3(h, h >> 10u, h >> 20u) & 1023u) / 1024.0;
}

void set_mapping(vec3 P, vec3 N) {
    mapP = P * uStrokeDensity;
    mapN = N;
    mapCellHash = cell_hash(floor(mapP / MAPPING_CELL));
    vec3 a = abs(N) + MAPPING_JITTER * (mapCellHash - 0.5);
    mapAxis = a.x >= max(a.y, a.z) ? 0 : (a.y >= a.z ? 1 : 2);
}

#ifdef DIRECTION_SURFACE
// the field in projection ``axis``'s (s, t) plane as its doubled-angle vector |.| (cos 2a, sin 2a)
vec2 stroke_direction(int axis) {
    vec2 d = vFieldDifference;
    return axis == 0 ? vec2(d.x, vFieldCross.x) : (axis == 1 ? vec2(d.y, vFieldCross.y) : vec2(d.x - d.y, vFieldCross.z));
}
#else
// the ring direction N x Y = (-N.z, N.x) in the Y projection's (x, z) plane (not normalized), pulled
// towards s where N is within RING_FALLBACK (in |N.x| + |N.z|) of vertical (a flat top)
vec2 stroke_direction(int axis) {
    vec2 d = vec2(-mapN.z, mapN.x);
    return d + vec2(max(RING_FALLBACK - abs(d.x) - abs(d.y), 0.0), 0.0);
}
#endif

#ifdef DIRECTION_SURFACE
// ``doubled`` (a doubled-angle vector, any length) turned to one of MAPPING_TURNS / 2 fixed orientations,
// the one before or after it at random (``h`` in [0, 1): stochastic rounding of its angle, taken in
// [0, pi)). Folded into the first octant (|.|, then min / max), the doubled angle is 0 to 2 steps of
// pi / 8 (x + 0.273 x (1 - x) on the octant, x = min/max, to 0.004 rad: cheaper than atan on llvmpipe),
// rounded with h, or with 1 - h where an odd number of mirrors folded it (so the turn is the one the
// rounding of the unfolded angle picks); the turn's (cos, sin) is one of three constants, mirrored back
// (each mirror of the doubled angle is one of the half angle: pi / 4 - a, pi / 2 - a, pi - a), so every
// fragment of a cell gets the same rigid rotation.
vec2 rounded_direction(vec2 doubled, float h) {
    vec2 m = abs(doubled);
    float x = min(m.x, m.y) / max(max(m.x, m.y), 1e-20);
    bool swap = m.y > m.x, xneg = doubled.x < 0.0, yneg = doubled.y < 0.0;
    float steps = floor(x * (0.7853982 + 0.273 * (1.0 - x)) * 2.5464791 + ((swap != xneg) != yneg ? 1.0 - h : h));
    // the half angle of the octant's steps 0, 1, 2: 0, pi / 16, pi / 8
    vec2 c = steps < 0.5 ? vec2(1.0, 0.0) : (steps < 1.5 ? vec2(0.98078528, 0.19509032) : vec2(0.92387953, 0.38268343));
    if (swap) c = vec2(c.x + c.y, c.x - c.y) * 0.70710678;
    if (xneg) c = c.yx;
    if (yneg) c.x = -c.x;
    return c;
}
#else
// through the diamond angle (|x| + |y| = 1 parametrises the circle monotonically: no trigonometry; any
// length of ``u`` will do); steps of 7 to 14 degrees
vec2 rounded_direction(vec2 u, float h) {
    float diamond = u.y / (abs(u.x) + abs(u.y) + 1e-20);                  // in [-1, 1]
    float angle = u.x >= 0.0 ? diamond : 2.0 - diamond;                   // in [-1, 3)
    angle = floor(angle * (MAPPING_TURNS / 4.0) + h) * (4.0 / MAPPING_TURNS);
    vec2 v = angle <= 1.0 ? vec2(1.0 - abs(angle), angle) : vec2(abs(angle - 2.0) - 1.0, 2.0 - angle);
    return v * inversesqrt(dot(v, v));
}
#endif

// atlas coordinates of projection ``axis``
vec2 projection_uv(int axis) {
    vec2 st = plane_st(mapP, axis);
#ifdef DIRECTION_SURFACE
    bool turned = true;
#elif defined MAPPING_AXES || defined MAPPING_DRAWN
    bool turned = false;
#else
    bool turned = axis == 1 && uMappingTurn > 0.5;
#endif
    if (turned) {
        // a rigid rotation taking the stroke direction onto s, its angle rounded stochastically per cell
        vec2 q = rounded_direction(stroke_direction(axis), mapCellHash.z);
        st = mat2(q.x, -q.y, q.y, q.x) * st;      // rotation by -angle(q)
    }
    return st_to_uv(st);
}

// the chosen projection's atlas coordinates (also the G-buffer's uv)
vec2 mapping_uv() {
#ifdef MAPPING_SEAMLESS
    return vUv;
#else
    return projection_uv(mapAxis);
#endif
}

#ifdef MAPPING_LEVEL
// ``tex`` (the mipmapped atlas) is not read: the draw's two levels, blended at the fragment's level;
// one fetch where the level is outside them (llvmpipe skips a branch no fragment of its 8-wide vector
// takes; two independent branches, so a vector with mixed weights fetches each level once: teapot
// 1024², CPU x Phong, one run: 1.32 against 1.35 for an if / else-if / else chain; no branch: +0.07)
vec4 mapped_array(sampler2DArray tex, float layer) {
    vec3 c = vec3(mapping_uv(), layer);
#ifdef MAPPING_SEAMLESS
    float level = vMappingLevel - vMappingDarkShift * smoothstep(DARK_TONE_LO, DARK_TONE_HI, mapDarkness);
#else
    float level = vMappingLevel;
#endif
    float w = clamp(level - uMappingLevelBase, 0.0, 1.0);
    vec4 fine = vec4(0.0), coarse = vec4(0.0);
    if (w < 1.0) fine = texture(uAtlasFine, c);
    if (w > 0.0) coarse = texture(uAtlasCoarse, c);
    return mix(fine, coarse, w);
}
#else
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
#endif
