    // body: needs lighting (and specTerm with HIGHLIGHTS); gives intensity (1 = paper). One fetch.
    float toneNorm = 1.0 - lighting;
#ifdef HIGHLIGHTS
    toneNorm *= 1.0 - smoothstep(0.1, 0.3, specTerm);
#endif
#if defined MAPPING_OBJECT || defined MAPPING_SEAMLESS
    vec2 thresholdTexel = mapped_2d(uThreshold).rg;
#elif defined DIRECTION_SURFACE || defined DIRECTION_SCREEN
    vec2 thresholdTexel = directed_2d(uThreshold).rg;
#else
    vec2 thresholdTexel = texture(uThreshold, vUv).rg;
#endif
    float thresholdGap = thresholdTexel.r - toneNorm;   // > 0: still paper
    float thresholdWidth = max(thresholdTexel.g, 0.5 * uThresholdSoftness * fwidth(thresholdGap));
    float intensity = clamp(thresholdGap / (2.0 * max(thresholdWidth, 1e-5)) + 0.5, 0.0, 1.0);
