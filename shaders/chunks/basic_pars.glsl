uniform vec3 uKe;
uniform vec3 uKa;
uniform vec3 uKd;
uniform vec3 uGlobalAmbient;
#ifdef HIGHLIGHTS
uniform vec3 uKs;
#endif

vec3 basic_color(Surface s) {
    vec3 c = uKe + uKa * uGlobalAmbient + uKd * uLightColor * max(s.NdotL, 0.0);
#ifdef HIGHLIGHTS
    c += uKs * uLightColor * s.specTerm;
#endif
    return clamp(c, 0.0, 1.0);
}
