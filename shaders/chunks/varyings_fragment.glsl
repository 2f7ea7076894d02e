in vec3 vPosition;
in vec3 vNormal;
in vec2 vUv;
#if !defined FRAGMENT_LIGHTING && defined SHADER_BASIC
in vec3 vColor;
#elif !defined FRAGMENT_LIGHTING && (defined SHADER_TOON || defined SHADER_PENINK)
in vec4 vTerms;     // max(N.L,0), lighting, specTerm, max(N.V,0)
#endif
