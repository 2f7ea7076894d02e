// 1D ramps: nearest + clamp, read with texelFetch (index floor(x * width) clamped), linear data.
float ramp_at(sampler2D ramp, float x) {
    int width = textureSize(ramp, 0).x;
    int i = clamp(int(floor(x * float(width))), 0, width - 1);
    return texelFetch(ramp, ivec2(i, 0), 0).r;
}
