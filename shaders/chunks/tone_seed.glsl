    // body: the seed's exact lookup (keeps its tile bleeding and band popping)
    float tileOffset = lighting < 0.2 ? 0.8 : (lighting < 0.4 ? 0.6 : (lighting < 0.6 ? 0.4 : 0.2));
#ifdef HIGHLIGHTS
    if (specTerm > 0.2) tileOffset = 0.0;
#endif
    float intensity = texture(uStrip, vec2(vUv.x * 0.2 + tileOffset, vUv.y)).r;
