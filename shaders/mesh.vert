#version 330 core
#include <common>
in vec3 in_position;
in vec3 in_normal;
in vec2 in_texcoord_0;
uniform mat4 uViewProjection;
uniform vec2 uUvScale;
out vec3 vPosition;
out vec3 vNormal;
out vec2 vUv;
#ifdef DIRECTION_SURFACE
in vec3 in_field_diagonal;       // the mesh's direction field as T T^T (renderer.meshes.directions)
in vec3 in_field_off_diagonal;
#ifdef MAPPING_OBJECT
// the object projections' doubled-angle vectors (M_ss - M_tt, 2 M_st) of M = T T^T, linear in M
// (shaders/chunks/mapping_pars.glsl): X (y, z), Y (x, z), Z (y, x) -> (yy - zz, 2 yz), (xx - zz, 2 xz),
// (yy - xx, 2 xy): five numbers
out vec2 vFieldDifference;     // yy - zz, xx - zz
out vec3 vFieldCross;          // 2 yz, 2 xz, 2 xy
#else
out vec3 vFieldDiagonal;
out vec3 vFieldOffDiagonal;
#endif
#endif

#if !defined FRAGMENT_LIGHTING && (defined SHADER_BASIC || defined SHADER_TOON || defined SHADER_PENINK)
#define VERTEX_LIGHTING
#include <lighting_pars>
#endif
#ifdef MAPPING_LEVEL
// the object mapping's mip level (shaders/chunks/mapping_pars.glsl): texels per pixel where the surface
// faces the camera, from the depth alone, raised by the foreshortening only beyond GRAZING_LEVELS
uniform float uStrokeDensity;     // atlas tiles per unit length
uniform float uMappingTexels;     // texels along a tile side (level 0)
uniform float uPixelFootprint;    // side of a pixel at clip w = 1 on a plane facing the camera: 2 / (P11 H)
out float vMappingLevel;
#ifndef VERTEX_LIGHTING
uniform vec3 uEye;
#endif
#ifdef MAPPING_SEAMLESS
// the seamless coordinates (renderer.meshes.seamless): isotropic and uMappingLevelBias coarser (steady under
// a turntable); a dark tone takes back up to DARK_LEVELS of the foreshortening and the bias
// (vMappingDarkShift, shaders/chunks/mapping_pars.glsl), so its crossing hatches do not blur into one
#define GRAZING_LEVELS 0.0
#define DARK_LEVELS 1.5
uniform float uMappingLevelBias;
out float vMappingDarkShift;
#elif defined MAPPING_DRAWN
#define GRAZING_LEVELS 0.0        // isotropic: the whole foreshortening (README, "At the project's flicker step")
#else
#define GRAZING_LEVELS 2.0
#endif
#endif
#if defined VERTEX_LIGHTING && defined SHADER_BASIC
#include <basic_pars>
out vec3 vColor;
#elif defined VERTEX_LIGHTING
out vec4 vTerms;
#endif

void main() {
    vPosition = in_position;
    vNormal = in_normal;
    vUv = in_texcoord_0 * uUvScale;
#ifdef DIRECTION_SURFACE
#ifdef MAPPING_OBJECT
    vFieldDifference = in_field_diagonal.yx - in_field_diagonal.z;
    vFieldCross = 2.0 * in_field_off_diagonal.yzx;
#else
    vFieldDiagonal = in_field_diagonal;
    vFieldOffDiagonal = in_field_off_diagonal;
#endif
#endif
    gl_Position = uViewProjection * vec4(in_position, 1.0);
#ifdef MAPPING_LEVEL
    float facing = log2(max(gl_Position.w, 1e-6) * uPixelFootprint * uStrokeDensity * uMappingTexels);
    float cosine = abs(dot(safe_normalize(in_normal, vec3(0.0, 1.0, 0.0)),
                           safe_normalize(uEye - in_position, vec3(0.0, 1.0, 0.0))));
    float grazing = -log2(max(cosine, 1e-3));
    vMappingLevel = facing + max(0.0, grazing - GRAZING_LEVELS);
#ifdef MAPPING_SEAMLESS
    vMappingLevel += uMappingLevelBias;
    vMappingDarkShift = min(grazing, DARK_LEVELS) + uMappingLevelBias;
#endif
#endif
#ifdef VERTEX_LIGHTING
    // no face normal per vertex: a zero normal falls back to the view direction
    Surface s = surface_at(in_position, in_normal, safe_normalize(uEye - in_position, vec3(0.0, 1.0, 0.0)));
#ifdef SHADER_BASIC
    vColor = basic_color(s);
#else
    float d = max(s.NdotL, 0.0);
#ifdef HIGHLIGHTS
    vTerms = vec4(d, tone_lighting(d), s.specTerm, max(s.NdotV, 0.0));
#else
    vTerms = vec4(d, tone_lighting(d), 0.0, max(s.NdotV, 0.0));
#endif
#endif
#endif
}
