// Stroke direction: atlas lookup coordinates and their screen derivatives, set per fragment by
// set_direction(); the tone chunks fetch through directed_array() / directed_2d() (textureGrad).
#ifdef DIRECTION_SCREEN
uniform float uScreenTile;   // pixels per atlas tile: the atlas is fixed on the page
#endif
vec2 dirUv0;
vec2 dirDx0;
vec2 dirDy0;
#ifdef DIRECTION_SURFACE
#define DIRECTION_STEPS 8.0
in vec3 vFieldDiagonal;      // T T^T: xx, yy, zz
in vec3 vFieldOffDiagonal;   // T T^T: xy, yz, xz
vec2 dirUv1;
vec2 dirDx1;
vec2 dirDy1;
float dirWeight;

mat2 uv_rotation(float angle) {
    float c = cos(angle), s = sin(angle);
    return mat2(c, -s, s, c);   // rotation by -angle (columns)
}
#endif

void set_direction(vec3 P, vec3 N, vec2 uv) {
#ifdef DIRECTION_SCREEN
    dirUv0 = gl_FragCoord.xy / uScreenTile;
    dirDx0 = vec2(1.0 / uScreenTile, 0.0);
    dirDy0 = vec2(0.0, 1.0 / uScreenTile);
#endif
#ifdef DIRECTION_SURFACE
    // the mesh's direction field T (renderer.meshes.directions; interpolated as T T^T, T read from
    // its column of largest diagonal), expressed in uv through the per-fragment Jacobian
    vec3 dPdx = dFdx(P), dPdy = dFdy(P);
    vec2 duvdx = dFdx(uv), duvdy = dFdy(uv);
    vec3 dg = vFieldDiagonal, od = vFieldOffDiagonal;
    vec3 T = dg.x >= max(dg.y, dg.z) ? vec3(dg.x, od.x, od.z) : (dg.y >= dg.z ? vec3(od.x, dg.y, od.y) : vec3(od.z, od.y, dg.z));
    T = T - N * dot(N, T);
    float a = dot(dPdx, dPdx), b = dot(dPdx, dPdy), c = dot(dPdy, dPdy);
    vec2 r = vec2(dot(dPdx, T), dot(dPdy, T));
    float det = a * c - b * b;
    vec2 s = det > 1e-30 ? vec2(c * r.x - b * r.y, a * r.y - b * r.x) / det : vec2(1.0, 0.0);
    vec2 d = duvdx * s.x + duvdy * s.y;
    float angle = dot(d, d) > 1e-30 ? atan(d.y, d.x) : 0.0;
    // strokes are undirected: angle mod pi, quantized to DIRECTION_STEPS fixed rotations (no swirl),
    // the two nearest blended over the middle 60 % of a step (elsewhere one fetch)
    float q = mod(angle, 3.14159265) / (3.14159265 / DIRECTION_STEPS);
    float k = floor(q);
    dirWeight = smoothstep(0.2, 0.8, q - k);
    mat2 R0 = uv_rotation(k * 3.14159265 / DIRECTION_STEPS);
    mat2 R1 = uv_rotation((k + 1.0) * 3.14159265 / DIRECTION_STEPS);
    dirUv0 = R0 * uv; dirDx0 = R0 * duvdx; dirDy0 = R0 * duvdy;
    dirUv1 = R1 * uv; dirDx1 = R1 * duvdx; dirDy1 = R1 * duvdy;
#endif
}

#ifdef MODE_ARRAY
vec4 directed_array(sampler2DArray tex, float layer) {
#ifdef DIRECTION_SURFACE
    vec4 a = vec4(0.0);
    if (dirWeight < 1.0) a = textureGrad(tex, vec3(dirUv0, layer), dirDx0, dirDy0);
    if (dirWeight > 0.0) a = mix(a, textureGrad(tex, vec3(dirUv1, layer), dirDx1, dirDy1), dirWeight);
#else
    vec4 a = textureGrad(tex, vec3(dirUv0, layer), dirDx0, dirDy0);
#endif
    return a;
}
#endif

#ifdef MODE_THRESHOLD
vec4 directed_2d(sampler2D tex) {
#ifdef DIRECTION_SURFACE
    vec4 a = vec4(0.0);
    if (dirWeight < 1.0) a = textureGrad(tex, dirUv0, dirDx0, dirDy0);
    if (dirWeight > 0.0) a = mix(a, textureGrad(tex, dirUv1, dirDx1, dirDy1), dirWeight);
#else
    vec4 a = textureGrad(tex, dirUv0, dirDx0, dirDy0);
#endif
    return a;
}
#endif
