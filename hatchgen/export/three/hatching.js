// hatchgen pen-and-ink material for three.js (written by `hatchgen export ATLAS --engine three`).
//
//   import { loadHatchingAtlas, createHatchingMaterial, loadToonRamp } from './hatching.js';
//   const atlas = await loadHatchingAtlas('./crosshatch.hatching.json');
//   mesh.material = createHatchingMaterial({ atlas });
//
// The atlas is hatchgen's packed layout: RGBA8 layer k holds tones 3k..3k+3, so the two tones
// next to any tone position come from ONE texture fetch. Each layer is a THREE.DataTexture whose
// mip chain is hatchgen's own levels (texture.mipmaps, generateMipmaps = false): three.js uploads
// every level as given, the driver builds none. (A DataArrayTexture would upload level 0 only.)
//
// The tone follows three.js's own scene lights (ShaderMaterial with lights: true): directional,
// point and spot lights (and three.js's internal sun lights), plus ambient light (hemisphere lights and
// light probes are not read), as
//   lighting = clamp(sum over lights of max(N.L, 0) * mean(light colour) + mean(ambient), 0, 1)
// which is hatchrender's pen-and-ink tone driver; tone position = (1 - lighting) * (T - 1),
// the two neighbouring tones blended by its fraction, lowered to paper in highlights, and
// multiplied by the silhouette (edge) ramp at N.V -- hatchrender's array mode.
import * as THREE from 'three';

const FORMAT = 'hatchgen-three-atlas';

async function fetchOk(url, kind) {
	const response = await fetch(url);
	if (!response.ok) throw new Error(`hatching: cannot load ${kind} ${url} (HTTP ${response.status})`);
	return response;
}

function rampTexture(values) {
	const width = values.length;
	const data = new Uint8Array(width * 4);
	for (let i = 0; i < width; i++) data.set([values[i], values[i], values[i], 255], 4 * i);
	const texture = new THREE.DataTexture(data, width, 1, THREE.RGBAFormat, THREE.UnsignedByteType);
	texture.minFilter = THREE.NearestFilter;
	texture.magFilter = THREE.NearestFilter;
	texture.wrapS = texture.wrapT = THREE.ClampToEdgeWrapping;
	texture.generateMipmaps = false;
	texture.colorSpace = THREE.NoColorSpace;
	texture.needsUpdate = true;
	return texture;
}

/** Load an exported atlas: {name, tones, layers, size, levels, darkness, textures: [DataTexture]}. */
export async function loadHatchingAtlas(url) {
	const base = new URL(url, document.baseURI);
	const manifest = await (await fetchOk(base, 'atlas manifest')).json();
	if (manifest.format !== FORMAT || manifest.version !== 1) {
		throw new Error(`hatching: ${url} is not a ${FORMAT} version 1 manifest`);
	}
	const bytes = new Uint8Array(await (await fetchOk(new URL(manifest.data, base), 'atlas data')).arrayBuffer());
	if (bytes.length !== manifest.bytes) {
		throw new Error(`hatching: ${manifest.data} has ${bytes.length} bytes, the manifest says ${manifest.bytes}`);
	}
	const textures = [];
	for (let layer = 0; layer < manifest.layers; layer++) {
		const mipmaps = manifest.levels.map((level) => {
			const layerBytes = level.side * level.side * 4;
			const start = level.offset + layer * layerBytes;
			return { data: bytes.subarray(start, start + layerBytes), width: level.side, height: level.side };
		});
		const texture = new THREE.DataTexture(mipmaps[0].data, manifest.size, manifest.size,
			THREE.RGBAFormat, THREE.UnsignedByteType);
		texture.mipmaps = mipmaps;
		texture.generateMipmaps = false;
		texture.wrapS = texture.wrapT = THREE.RepeatWrapping;
		texture.magFilter = THREE.LinearFilter;
		texture.minFilter = mipmaps.length > 1 ? THREE.LinearMipmapLinearFilter : THREE.LinearFilter;
		texture.colorSpace = THREE.NoColorSpace;
		texture.flipY = false;
		texture.unpackAlignment = 1;
		texture.needsUpdate = true;
		textures.push(texture);
	}
	return { ...manifest, textures, edgeRamp: rampTexture(manifest.edge_ramp) };
}

/** A toon ramp PNG for MeshToonMaterial.gradientMap: nearest, clamp-to-edge, no mips, linear data. */
export async function loadToonRamp(url) {
	const texture = await new THREE.TextureLoader().loadAsync(url);
	texture.minFilter = THREE.NearestFilter;
	texture.magFilter = THREE.NearestFilter;
	texture.wrapS = texture.wrapT = THREE.ClampToEdgeWrapping;
	texture.generateMipmaps = false;
	texture.colorSpace = THREE.NoColorSpace;
	return texture;
}

const vertexShader = /* glsl */`
uniform vec2 uvScale;
varying vec3 vNormal;
varying vec3 vViewPosition;
varying vec2 vUv;
varying vec2 vClipYW;
void main() {
	vUv = uv * uvScale;
	vec4 mvPosition = modelViewMatrix * vec4(position, 1.0);
	vViewPosition = -mvPosition.xyz;
	vNormal = normalMatrix * normal;
	gl_Position = projectionMatrix * mvPosition;
	vClipYW = gl_Position.yw;
}
`;

function layerFetch(layers, fetch) {
	let code = 'vec4 atlasTexel(float layer, vec2 uv, vec2 ddx, vec2 ddy) {\n';
	if (fetch === 'all') {
		// every layer fetched, the right one selected without a branch (the alternative the benchmark measures)
		code += '\tvec4 texel = vec4(0.0);\n';
		for (let k = 0; k < layers; k++) {
			code += `\ttexel += (abs(layer - ${k}.0) < 0.5 ? 1.0 : 0.0) * textureGrad(atlasLayer${k}, uv, ddx, ddy);\n`;
		}
		return code + '\treturn texel;\n}\n';
	}
	// one fetch per fragment: a branch picks the layer; textureGrad with derivatives taken outside it
	for (let k = 0; k < layers - 1; k++) {
		code += `\tif (layer < ${k}.5) return textureGrad(atlasLayer${k}, uv, ddx, ddy);\n`;
	}
	code += `\treturn textureGrad(atlasLayer${layers - 1}, uv, ddx, ddy);\n}\n`;
	return code;
}

function fragmentShader(layers, fetch) {
	let samplers = '';
	for (let k = 0; k < layers; k++) samplers += `uniform sampler2D atlasLayer${k};\n`;
	return /* glsl */`
#include <common>
#include <lights_pars_begin>
${samplers}
uniform sampler2D edgeRamp;
uniform vec3 ink;
uniform vec3 paper;
uniform float shininess;
uniform float toneOverride;
uniform float edgeScale;   // the manifest's edge_threshold / edge_band
varying vec3 vNormal;
varying vec3 vViewPosition;
varying vec2 vUv;
varying vec2 vClipYW;

${layerFetch(layers, fetch)}
float lightMean(vec3 color) { return dot(color, vec3(1.0 / 3.0)); }

void addLight(IncidentLight light, vec3 N, vec3 V, inout float lighting, inout float spec) {
	if (!light.visible) return;
	float NdotL = dot(N, light.direction);
	lighting += max(NdotL, 0.0) * lightMean(light.color);
#ifdef HIGHLIGHTS
	vec3 H = normalize(light.direction + V);
	float facing = NdotL > 0.0 ? 1.0 : 0.0;
	spec = max(spec, facing * (shininess <= 0.0 ? 1.0 : pow(max(dot(N, H), 0.0), shininess)));
#endif
}

float rampAt(sampler2D ramp, float x) {
	int width = textureSize(ramp, 0).x;
	int i = clamp(int(floor(x * float(width))), 0, width - 1);
	return texelFetch(ramp, ivec2(i, 0), 0).r;
}

// the edge ramp at N.V kept to a band along the silhouette, as hatchrender's (shaders/chunks/edge_pars.glsl):
// where N.V / |grad N.V| (pixels to N.V = 0) exceeds edge_band of the frame height (2 / |d ndc.y / d pixel|) the
// index is raised above the threshold, so a flat face at a grazing angle keeps its hatching
float edgeFactor(float viewTerm) {
	float frameHeight = 2.0 / max(abs(dFdy(vClipYW.x / vClipYW.y)), 1e-9);
	float slope = length(vec2(dFdx(viewTerm), dFdy(viewTerm)));
	float distance = viewTerm / max(slope, 1e-9);
	return rampAt(edgeRamp, max(viewTerm, distance * edgeScale / frameHeight));
}

void main() {
	vec2 ddx = dFdx(vUv);
	vec2 ddy = dFdy(vUv);
	vec3 N = normalize(vNormal);
	vec3 V = isOrthographic ? vec3(0.0, 0.0, 1.0) : normalize(vViewPosition);
	if (dot(N, V) < 0.0) N = -N;   // two-sided, as hatchrender
	vec3 P = -vViewPosition;
	float lighting = lightMean(ambientLightColor);
	float spec = 0.0;
	IncidentLight light;
#if NUM_DIR_LIGHTS > 0
	#pragma unroll_loop_start
	for (int i = 0; i < NUM_DIR_LIGHTS; i++) {
		getDirectionalLightInfo(directionalLights[i], light);
		addLight(light, N, V, lighting, spec);
	}
	#pragma unroll_loop_end
#endif
#if NUM_POINT_LIGHTS > 0
	#pragma unroll_loop_start
	for (int i = 0; i < NUM_POINT_LIGHTS; i++) {
		getPointLightInfo(pointLights[i], P, light);
		addLight(light, N, V, lighting, spec);
	}
	#pragma unroll_loop_end
#endif
#if NUM_SPOT_LIGHTS > 0
	#pragma unroll_loop_start
	for (int i = 0; i < NUM_SPOT_LIGHTS; i++) {
		getSpotLightInfo(spotLights[i], P, light);
		addLight(light, N, V, lighting, spec);
	}
	#pragma unroll_loop_end
#endif
#if NUM_SUN_LIGHTS > 0
	#pragma unroll_loop_start
	for (int i = 0; i < NUM_SUN_LIGHTS; i++) {
		getSunLightInfo(sunLights[i], light);
		addLight(light, N, V, lighting, spec);
	}
	#pragma unroll_loop_end
#endif
	lighting = clamp(lighting, 0.0, 1.0);
#ifdef OUTPUT_LIGHTING
	gl_FragColor = vec4(vec3(lighting), 1.0);
	return;
#endif
	float tonePosition = toneOverride >= 0.0 ? toneOverride : (1.0 - lighting) * (TONE_COUNT - 1.0);
#ifdef HIGHLIGHTS
	tonePosition *= 1.0 - smoothstep(0.1, 0.3, spec);
#endif
#ifdef BLEND
	float toneLayer = min(floor(min(tonePosition, TONE_COUNT - 2.0) / 3.0), TONE_LAYERS - 1.0);
	float toneLocal = tonePosition - 3.0 * toneLayer;
#else
	float toneNearest = floor(tonePosition + 0.5);
	float toneLayer = min(floor(toneNearest / 3.0), TONE_LAYERS - 1.0);
	float toneLocal = toneNearest - 3.0 * toneLayer;
#endif
	vec4 toneWeights = max(vec4(0.0), 1.0 - abs(vec4(0.0, 1.0, 2.0, 3.0) - toneLocal));
	float intensity = dot(atlasTexel(toneLayer, vUv, ddx, ddy), toneWeights);
	vec3 color = mix(ink, paper, intensity);
#ifdef SILHOUETTES
	color *= edgeFactor(max(dot(N, V), 0.0));
#endif
	gl_FragColor = vec4(color, 1.0);
}
`;
}

// the atlas holds display values and the material writes them unconverted (as hatchrender does),
// so ink and paper are given to the shader as display (sRGB) values too
function displayColor(value) {
	return new THREE.Color(value).convertLinearToSRGB();
}

function float(value) {
	return Number.isInteger(value) ? `${value}.0` : `${value}`;
}

/**
 * A ShaderMaterial drawing hatchgen's atlas, toned by the scene's lights.
 *
 * @param {object} options
 * @param {object} options.atlas       what loadHatchingAtlas returned
 * @param {number[]} [options.uvScale=[1, 1]]  atlas repeats per unit of the mesh's uv
 * @param {boolean} [options.highlights=true]  paper where the Phong highlight term > 0.1..0.3
 * @param {number} [options.shininess=32]
 * @param {boolean} [options.silhouettes=true] multiply by the edge ramp at N.V, kept to a band along the silhouette
 * @param {boolean} [options.blend=true]       blend the two neighbouring tones (else the nearest)
 * @param {THREE.ColorRepresentation} [options.ink=0x000000]
 * @param {THREE.ColorRepresentation} [options.paper=0xffffff]
 * @param {number} [options.tone]              a fixed tone position 0..T-1 instead of the lighting
 * @param {string} [options.output='hatching'] 'lighting' draws the tone driver as gray (for measuring)
 * @param {string} [options.fetch='one']     'one': one fetch per fragment (a branch picks the packed layer);
 *                                            'all': fetch every layer and select (no branch; for comparison)
 */
export function createHatchingMaterial({ atlas, uvScale = [1, 1], highlights = true, shininess = 32,
	silhouettes = true, blend = true, ink = 0x000000, paper = 0xffffff, tone, output = 'hatching', fetch = 'one' } = {}) {
	if (!atlas || !atlas.textures) throw new Error('createHatchingMaterial: pass {atlas} from loadHatchingAtlas');
	if (output !== 'hatching' && output !== 'lighting') {
		throw new Error(`createHatchingMaterial: output '${output}' (allowed: 'hatching', 'lighting')`);
	}
	if (fetch !== 'one' && fetch !== 'all') throw new Error(`createHatchingMaterial: fetch '${fetch}' (allowed: 'one', 'all')`);
	const uniforms = THREE.UniformsUtils.merge([THREE.UniformsLib.lights, {
		uvScale: { value: new THREE.Vector2(uvScale[0], uvScale[1]) },
		ink: { value: displayColor(ink) },
		paper: { value: displayColor(paper) },
		shininess: { value: shininess },
		toneOverride: { value: tone === undefined ? -1 : tone },
		edgeRamp: { value: null },
		edgeScale: { value: atlas.edge_threshold / atlas.edge_band },
	}]);
	// merge() clones textures; give the material the atlas's own objects
	uniforms.edgeRamp.value = atlas.edgeRamp;
	atlas.textures.forEach((texture, k) => { uniforms[`atlasLayer${k}`] = { value: texture }; });
	const defines = { TONE_COUNT: float(atlas.tones), TONE_LAYERS: float(atlas.layers) };
	if (highlights) defines.HIGHLIGHTS = '';
	if (silhouettes) defines.SILHOUETTES = '';
	if (blend) defines.BLEND = '';
	if (output === 'lighting') defines.OUTPUT_LIGHTING = '';
	return new THREE.ShaderMaterial({
		name: `hatching/${atlas.name}`, uniforms, defines, lights: true,
		vertexShader, fragmentShader: fragmentShader(atlas.layers, fetch),
	});
}
