// The area of the unit pixel square (centred on the pixel centre) on the inner side of a straight edge with unit
// normal n whose signed distance from the centre is d (d > 0: the centre is inside). Exact: the CDF at d of
// n.x*U1 + n.y*U2, U1 and U2 uniform on [-1/2, 1/2] (a trapezoid density). With a = max(|n.x|, |n.y|),
// b = min(...) and t = |d|: g = t / a - max(t - (a - b) / 2, 0)^2 / (2 a b) for t up to (a + b) / 2, where g
// reaches 1/2, and the area is 1/2 + sign(d) g. Split for a pass that covers many pixels per edge:
// box_constants(n) once per edge (1 / a, (a - b) / 2, 1 / (2 a b), (a + b) / 2), box_coverage_of(k, d) per
// pixel, with no division. Shared with renderer.gpu.aa_edge.box_coverage (numpy), which the tests compare with
// the true area.
vec4 box_constants(vec2 n) {
    float a = max(abs(n.x), abs(n.y));
    float b = min(abs(n.x), abs(n.y));
    return vec4(1.0 / max(a, 1e-6), 0.5 * (a - b), 1.0 / (2.0 * a * max(b, 1e-12)), 0.5 * (a + b));
}

float box_coverage_of(vec4 k, float d) {
    float t = min(abs(d), k.w);
    float u = max(t - k.y, 0.0);
    return clamp(0.5 + sign(d) * (t * k.x - u * u * k.z), 0.0, 1.0);
}
