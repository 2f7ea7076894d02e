// Light and view terms, exactly the SHADING DEFINITIONS shared with renderer.reference.
uniform vec3 uEye;
uniform vec4 uLightPosition;   // w = 1: point light at xyz; w = 0: direction towards the light
uniform vec3 uLightColor;
#ifdef HIGHLIGHTS
uniform float uShininess;
#endif

struct Surface {
    vec3 N;
    vec3 V;
    vec3 L;
    float NdotL;
    float NdotV;
#ifdef HIGHLIGHTS
    float specTerm;
#endif
};

Surface surface_at(vec3 P, vec3 normal, vec3 fallback) {
    Surface s;
    s.N = safe_normalize(normal, fallback);
    s.V = safe_normalize(uEye - P, s.N);
    if (dot(s.N, s.V) < 0.0) s.N = -s.N;           // two-sided lighting
    s.L = safe_normalize(uLightPosition.xyz - P * uLightPosition.w, s.N);
    s.NdotL = dot(s.N, s.L);
    s.NdotV = dot(s.N, s.V);
#ifdef HIGHLIGHTS
    vec3 H = safe_normalize(s.L + s.V, s.N);
    float facing = s.NdotL > 0.0 ? 1.0 : 0.0;
    s.specTerm = facing * (uShininess <= 0.0 ? 1.0 : pow(max(dot(s.N, H), 0.0), uShininess));
#endif
    return s;
}

// the pen-and-ink tone driver: clamp(max(N.L, 0) * mean(lightColor), 0, 1)
float tone_lighting(float diffuseTerm) {
    return clamp(diffuseTerm * dot(uLightColor, vec3(1.0 / 3.0)), 0.0, 1.0);
}
