// The seed's silhouette ramp (SILHOUETTES): ink where N.V is below the edge threshold, kept to a band
// along the silhouette. N.V / |grad N.V| (screen pixels) estimates a fragment's distance to the N.V = 0
// line; where that exceeds EDGE_BAND of the frame height the ramp's index is raised above the threshold,
// so the band never runs wider than EDGE_BAND: a flat face seen at a grazing angle (a box's top, a
// low-poly or CAD model's facet) has a nearly constant N.V, no silhouette runs through it, and it keeps its
// hatching (the seed's ramp filled it with ink). On a smooth model that fits the unit sphere, at the
// default camera, the band is narrower than the cap and the ramp reads as the seed's (1024²: teapot 0.02 %,
// sphere 0.00 %, torus 0.26 % of the pixels change; at 4 % the teapot's band narrowed where it is widest).
#include <ramp_pars>
uniform sampler2D uEdgeRamp;
uniform float uEdgeScale;       // [style].edge_threshold / (EDGE_BAND x frame height in pixels);
                                // EDGE_BAND: hatchgen.ramps.EDGE_BAND (renderer.gpu.bindings)

float edge_factor(float viewTerm) {
    float slope = length(vec2(dFdx(viewTerm), dFdy(viewTerm)));     // N.V per pixel
    float distance = viewTerm / max(slope, 1e-9);                   // pixels to N.V = 0, linearly
    float index = max(viewTerm, distance * uEdgeScale);
    return ramp_at(uEdgeRamp, index);
}
