    // body: needs lighting (and specTerm with HIGHLIGHTS); gives intensity (1 = paper)
    float tonePosition = (1.0 - lighting) * (TONE_COUNT - 1.0);
#ifdef MAPPING_SEAMLESS
    mapDarkness = 1.0 - lighting;
#endif
#ifdef HIGHLIGHTS
    tonePosition *= 1.0 - smoothstep(0.1, 0.3, specTerm);
#endif
#ifdef BLEND
    float toneLayer = min(floor(min(tonePosition, TONE_COUNT - 2.0) / 3.0), TONE_LAYERS - 1.0);
    float toneLocal = tonePosition - 3.0 * toneLayer;
#else
    float toneNearest = floor(tonePosition + 0.5);
    float toneLayer = min(floor(toneNearest / 3.0), TONE_LAYERS - 1.0);
    float toneLocal = toneNearest - 3.0 * toneLayer;
#endif
    // hat weights: channel j gets max(0, 1 - |j - toneLocal|) -> mix of floor/floor+1 by fract
    vec4 toneWeights = max(vec4(0.0), 1.0 - abs(vec4(0.0, 1.0, 2.0, 3.0) - toneLocal));
#if defined MAPPING_OBJECT || defined MAPPING_SEAMLESS
    float intensity = dot(mapped_array(uAtlas, toneLayer), toneWeights);
#elif defined DIRECTION_SURFACE || defined DIRECTION_SCREEN
    float intensity = dot(directed_array(uAtlas, toneLayer), toneWeights);
#else
    float intensity = dot(texture(uAtlas, vec3(vUv, toneLayer)), toneWeights);
#endif
