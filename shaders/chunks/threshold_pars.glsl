// Threshold texture (hatchgen.threshold): RG32F, r = tone position at which the texel inks, g = its
// ramp half-width (0 for crisp texels), both normalized to [0, 1] over the tones; its own mip levels.
uniform sampler2D uThreshold;
uniform float uThresholdSoftness;   // anti-aliasing width in pixels
