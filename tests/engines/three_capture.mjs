// Load pages of an exported three.js demo in headless Chromium (SwiftShader WebGL 2) and capture them.
//
//   node three_capture.mjs JOBS.json RESULT.json
//
// JOBS.json: {"jobs": [{"url": "...", "pixels": "out.rgba" | null, "frames": 0}]}; each page is loaded,
// waited for (document.title === "ready", set by index.html after its first frame), its pixels written
// as raw RGBA (top row first) and, with frames > 0, that many frame times measured in the page.
// RESULT.json: per job width, height, frame times, and every console error/warning, page error and
// failed request; plus the browser's version and WebGL renderer strings.
import { readFileSync, writeFileSync } from 'node:fs';
import puppeteer from 'puppeteer-core';

const [jobsFile, resultFile] = process.argv.slice(2);
const { jobs } = JSON.parse(readFileSync(jobsFile, 'utf8'));
const browser = await puppeteer.launch({
	executablePath: process.env.HATCHGEN_CHROMIUM || '/usr/bin/chromium',
	headless: true,
	args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist',
		'--disable-background-networking', '--disable-component-update', '--disable-default-apps',
		'--disable-extensions', '--disable-sync', '--no-first-run', '--no-default-browser-check',
		'--disable-dev-shm-usage', '--mute-audio', '--metrics-recording-only', '--password-store=basic'],
});
const results = [];
try {
	for (const job of jobs) {
		const page = await browser.newPage();
		const problems = [];
		page.on('console', (msg) => {
			if (msg.type() === 'error' || msg.type() === 'warn' || msg.type() === 'warning') problems.push(`console.${msg.type()}: ${msg.text()}`);
		});
		page.on('pageerror', (err) => problems.push(`pageerror: ${err.message}`));
		page.on('requestfailed', (req) => problems.push(`requestfailed: ${req.url()} ${req.failure()?.errorText}`));
		page.on('response', (res) => { if (res.status() >= 400) problems.push(`HTTP ${res.status()}: ${res.url()}`); });
		const result = { url: job.url, problems };
		try {
			await page.goto(job.url, { waitUntil: 'load', timeout: 120000 });
			await page.waitForFunction(() => document.title === 'ready' || document.title === 'failed',
				{ timeout: 120000, polling: 100 });
			const info = await page.evaluate(() => {
				const gl = document.querySelector('canvas').getContext('webgl2');
				const ext = gl.getExtension('WEBGL_debug_renderer_info');
				return { width: window.hatchgen.width, height: window.hatchgen.height,
					renderer: ext ? gl.getParameter(ext.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER) };
			});
			Object.assign(result, info);
			if (job.pixels) {
				const base64 = await page.evaluate(() => window.hatchgen.pixels());
				writeFileSync(job.pixels, Buffer.from(base64, 'base64'));
			}
			if (job.frames) result.frame_ms = await page.evaluate((n) => window.hatchgen.frameTimes(n), job.frames);
		} catch (err) {
			problems.push(`capture: ${err.message}`);
		}
		results.push(result);
		await page.close();
	}
	writeFileSync(resultFile, JSON.stringify({ browser: await browser.version(), results }, null, 1));
} finally {
	await browser.close();
}
