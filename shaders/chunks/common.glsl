// safe_normalize(v, fallback) = v / |v| if |v|^2 > 1e-24 else fallback (shared with renderer.reference)
vec3 safe_normalize(vec3 v, vec3 fallback) {
    float d = dot(v, v);
    return d > 1e-24 ? v / sqrt(d) : fallback;
}
