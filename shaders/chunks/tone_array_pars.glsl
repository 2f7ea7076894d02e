// Packed atlas: RGBA8 layers, layer k holds tones 3k..3k+3 (overlapping by one), so the two
// tones adjacent to any tone position are in one texel: one fetch per fragment.
uniform sampler2DArray uAtlas;
