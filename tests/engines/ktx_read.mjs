// Read KTX2 files with ktx-parse (the reader three.js users have) and print what it found as JSON.
//   node ktx_read.mjs FILE...
// Per file: the header fields, the first Data Format Descriptor, the key/value strings, and per level
// (largest first) its byte length and the SHA-256 of its bytes, so the caller can compare pixels.
import { createHash } from 'node:crypto';
import { readFileSync } from 'node:fs';
import { read } from 'ktx-parse';

const out = {};
for (const file of process.argv.slice(2)) {
	const c = read(new Uint8Array(readFileSync(file)));
	const dfd = c.dataFormatDescriptor[0];
	out[file] = {
		vkFormat: c.vkFormat, typeSize: c.typeSize, pixelWidth: c.pixelWidth, pixelHeight: c.pixelHeight,
		pixelDepth: c.pixelDepth, layerCount: c.layerCount, faceCount: c.faceCount, levelCount: c.levelCount,
		supercompressionScheme: c.supercompressionScheme,
		dfd: { vendorId: dfd.vendorId, descriptorType: dfd.descriptorType, versionNumber: dfd.versionNumber,
			colorModel: dfd.colorModel, colorPrimaries: dfd.colorPrimaries, transferFunction: dfd.transferFunction,
			flags: dfd.flags, texelBlockDimension: dfd.texelBlockDimension, bytesPlane: dfd.bytesPlane,
			samples: dfd.samples },
		keyValue: Object.fromEntries(Object.entries(c.keyValue).map(([k, v]) => [k, typeof v === 'string' ? v : `bytes:${v.length}`])),
		levels: c.levels.map((level) => ({ byteLength: level.levelData.byteLength, uncompressedByteLength: level.uncompressedByteLength,
			sha256: createHash('sha256').update(level.levelData).digest('hex') })),
	};
}
process.stdout.write(JSON.stringify(out));
