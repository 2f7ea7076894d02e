    // body: diffuseTerm = max(N.L,0), lighting, viewTerm = max(N.V,0), specTerm (HIGHLIGHTS)
#ifdef FRAGMENT_LIGHTING
    vec3 geometricNormal = cross(dFdx(vPosition), dFdy(vPosition));
    Surface s = surface_at(vPosition, vNormal,
                           safe_normalize(geometricNormal, safe_normalize(uEye - vPosition, vec3(0.0, 1.0, 0.0))));
    float diffuseTerm = max(s.NdotL, 0.0);
    float viewTerm = max(s.NdotV, 0.0);
#ifdef HIGHLIGHTS
    float specTerm = s.specTerm;
#endif
#else
    float diffuseTerm = vTerms.x;
    float viewTerm = vTerms.w;
#ifdef HIGHLIGHTS
    float specTerm = vTerms.z;
#endif
#endif
    float lighting = tone_lighting(diffuseTerm);
