// Bundles the HMI: src/main.js (and three.js) → OUT/assets/app.js + app.css, src/index.html → OUT.
//   node build.mjs --outdir OUT --node-modules DIR
// DIR is where `npm ci` put the packages (the CMake target keeps it in the build tree).
import { createRequire } from 'node:module';
import { copyFileSync, mkdirSync, renameSync, rmSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const arg = (name, fallback) => {
  const i = process.argv.indexOf(name);
  return i > 0 && process.argv[i + 1] ? resolve(process.argv[i + 1]) : fallback;
};
const outdir = arg('--outdir', join(here, 'dist'));
const nodeModules = arg('--node-modules', join(here, 'node_modules'));
const esbuild = createRequire(join(nodeModules, 'noop.js'))('esbuild');

// Built next to the target and renamed into place, so a running orchestrator never serves half a bundle.
const tmp = `${outdir}.tmp`;
rmSync(tmp, { recursive: true, force: true });
mkdirSync(join(tmp, 'assets'), { recursive: true });
await esbuild.build({
  entryPoints: { app: join(here, 'src/main.js') },
  bundle: true,
  format: 'esm',
  target: 'es2022',
  minify: true,
  sourcemap: 'linked',
  outdir: join(tmp, 'assets'),
  nodePaths: [nodeModules],
  logLevel: 'warning',
  legalComments: 'linked',
});
copyFileSync(join(here, 'src/index.html'), join(tmp, 'index.html'));
rmSync(outdir, { recursive: true, force: true });
renameSync(tmp, outdir);
console.log(`HMI bundle written to ${outdir}`);
