// Bundles the viewer (src/viewer.js and three.js) into one file named by its content hash and
// writes index.html naming it, into OUT_DIR (emptied first). Run by CMake (web/viewer.cmake) after
// `npm ci`; needs no network.
//   node build.mjs OUT_DIR [NODE_MODULES_DIR]   (default: web/node_modules)
import { createHash } from 'node:crypto';
import { mkdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const [outDir, nodeModules = join(here, 'node_modules')] = process.argv.slice(2);
if (!outDir) {
  console.error('usage: node build.mjs OUT_DIR [NODE_MODULES_DIR]');
  process.exit(2);
}
// esbuild from where npm ci put it (the build directory), not from beside this file.
const { build } = createRequire(resolve(nodeModules, 'noop.js'))('esbuild');

const result = await build({
  entryPoints: [join(here, 'src', 'viewer.js')],
  bundle: true,
  minify: true,
  format: 'esm',
  target: 'es2020',
  write: false,
  outfile: 'viewer.js',
  nodePaths: [nodeModules],  // the sources stay in web/src, the packages where npm ci put them
  legalComments: 'eof',      // three.js's MIT notice stays in the bundle
  logLevel: 'warning',
});
const js = result.outputFiles[0].contents;
const bundle = `viewer-${createHash('sha256').update(js).digest('hex').slice(0, 16)}.js`;
const page = readFileSync(join(here, 'src', 'index.html'), 'utf8').replace('%VIEWER_JS%', bundle);

rmSync(outDir, { recursive: true, force: true });
mkdirSync(outDir, { recursive: true });
writeFileSync(join(outDir, bundle), js);
writeFileSync(join(outDir, 'index.html'), page);
console.log(`viewer: ${bundle} (${js.length} bytes) and index.html in ${outDir}`);
