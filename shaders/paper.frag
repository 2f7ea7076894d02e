#version 330 core
// Paper grain (hatchgen.paper, fixed on the page): the frame is multiplied by 1 - strength (1 - grain).
uniform sampler2D uGrain;
uniform float uStrength;
uniform float uScale;   // grain texels per pixel
out vec4 fragColor;

void main() {
    float grain = texture(uGrain, gl_FragCoord.xy * uScale / vec2(textureSize(uGrain, 0))).r;
    fragColor = vec4(vec3(1.0 - uStrength * (1.0 - grain)), 1.0);
}
