// Builds dist/ from src/: the viewer bundled with three.js into one IIFE (the page
// inlines it in a <script> whose hash the CSP names), the stylesheet, and three's
// license (the page carries it in a comment). The output depends only on the sources
// and the pinned packages (no timestamps, no absolute paths), so CI can rebuild and
// diff it. Checks that each file can be inlined where the Rust host puts it.

import { build, transform } from 'esbuild';
import { mkdir, readFile, writeFile } from 'node:fs/promises';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const dist = join(here, 'dist');
await mkdir(dist, { recursive: true });

const result = await build({
  absWorkingDir: here,
  entryPoints: ['src/main.js'],
  bundle: true,
  format: 'iife',
  minify: true,
  target: 'es2020',
  legalComments: 'inline', // three's @license header stays in the bundle
  charset: 'ascii', // every non-ASCII character escaped: the page's bytes are the hash's bytes
  sourcemap: false,
  write: false,
  logLevel: 'warning',
  outfile: 'dist/viewer.js',
});
const script = result.outputFiles[0].text;

const css = (await transform(await readFile(join(here, 'src/viewer.css'), 'utf8'), { loader: 'css', minify: true, charset: 'ascii' })).code;
const license = await readFile(join(here, 'node_modules/three/LICENSE'), 'utf8');

// What would end the element the Rust host inlines each text into.
const refuse = (name, text, patterns) => {
  for (const p of patterns) {
    if (p.test(text)) throw new Error(`${name} cannot be inlined: it contains ${p}`);
  }
};
refuse('viewer.js', script, [/<\/script/i, /<!--/, /<script/i]);
refuse('viewer.css', css, [/<\/style/i]);
refuse('THREE_LICENSE.txt', license, [/-->/, /--!>/, /<!--/]);
if (/\/(home|root|tmp|work|Users)\//.test(script)) throw new Error('viewer.js names an absolute path');

// A file whose bytes are already these is left as it is: the Rust host inlines these
// files, so a new modification time alone would make cargo compile it again.
const writeIfChanged = async (name, text) => {
  const path = join(dist, name);
  const old = await readFile(path, 'utf8').catch(() => null);
  if (old !== text) await writeFile(path, text);
};
await writeIfChanged('viewer.js', script);
await writeIfChanged('viewer.css', css);
await writeIfChanged('THREE_LICENSE.txt', license);
console.log(`dist/viewer.js ${script.length} bytes, dist/viewer.css ${css.length} bytes`);
