#version 330 core
// Screen-space edges over the G-buffer-lite: coverage changes, depth creases (second difference of
// the eye distance, relative) and normal discontinuities above the crease angle, tested at radius
// uRadius and uRadius / 2 in 8 directions; the fraction of hits gives an anti-aliased line.
uniform sampler2D uGeometry;
uniform float uRadius;        // half the line width, pixels
uniform float uCreaseCos;     // cos(crease angle)
uniform float uDepthTolerance;
uniform vec3 uInk;
out vec4 fragColor;

vec4 at(vec2 p) {
    return texelFetch(uGeometry, ivec2(clamp(p, vec2(0.0), vec2(textureSize(uGeometry, 0) - 1))), 0);
}

float discontinuity(vec4 c, vec4 a, vec4 b) {
    bool cc = c.w > 0.0, ca = a.w > 0.0, cb = b.w > 0.0;
    if (cc != ca || cc != cb) return 1.0;
    if (!cc) return 0.0;
    if (dot(c.xyz, a.xyz) < uCreaseCos || dot(c.xyz, b.xyz) < uCreaseCos) return 1.0;
    return abs(a.w + b.w - 2.0 * c.w) > uDepthTolerance * c.w ? 1.0 : 0.0;
}

void main() {
    vec2 p = gl_FragCoord.xy;
    vec4 c = at(p);
    float hits = 0.0;
    for (int k = 0; k < 4; ++k) {
        float angle = float(k) * 0.78539816;
        vec2 d = vec2(cos(angle), sin(angle));
        hits += discontinuity(c, at(p + d * uRadius), at(p - d * uRadius));
        hits += discontinuity(c, at(p + d * 0.5 * uRadius), at(p - d * 0.5 * uRadius));
    }
    float alpha = clamp(hits / 3.0, 0.0, 1.0);
    if (alpha <= 0.0) discard;
    fragColor = vec4(uInk, alpha);
}
