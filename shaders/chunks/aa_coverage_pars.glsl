// box_coverage(n, d): the area of the unit pixel square (centred on the pixel centre) on the inner side of a
// straight edge with unit normal n whose signed distance from the centre is d (d > 0: the centre is inside).
// Exact: the CDF at d of n.x*U1 + n.y*U2, U1 and U2 uniform on [-1/2, 1/2] (a trapezoid density).
// Shared with renderer.gpu.aa_edge.box_coverage (numpy), which the tests compare with the true area.
float box_coverage(vec2 n, float d) {
    float a = max(abs(n.x), abs(n.y));
    float b = min(abs(n.x), abs(n.y));
    float t = abs(d);
    float inner = 0.5 * (a - b);
    float g;
    if (t <= inner) {
        g = t / max(a, 1e-6);
    } else if (t < 0.5 * (a + b)) {
        float u = t - inner;
        g = inner / a + u / a - u * u / (2.0 * a * b);
    } else {
        g = 0.5;
    }
    return clamp(0.5 + sign(d) * g, 0.0, 1.0);
}
