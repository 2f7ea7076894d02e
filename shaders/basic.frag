#version 330 core
#include <common>
#include <varyings_fragment>
#ifdef FRAGMENT_LIGHTING
#include <lighting_pars>
#include <basic_pars>
#endif
out vec4 fragColor;

void main() {
#ifdef FRAGMENT_LIGHTING
    vec3 geometricNormal = cross(dFdx(vPosition), dFdy(vPosition));
    Surface s = surface_at(vPosition, vNormal,
                           safe_normalize(geometricNormal, safe_normalize(uEye - vPosition, vec3(0.0, 1.0, 0.0))));
    fragColor = vec4(basic_color(s), 1.0);
#else
    fragColor = vec4(vColor, 1.0);
#endif
}
