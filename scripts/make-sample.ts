/**
 * Regenerates the bundled sample model under public/ (`npm run sample`). The output is
 * deterministic: running it again gives identical bytes (a test checks this).
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { makeSample } from './sample/toonbot.js';

const publicDir = join(dirname(fileURLToPath(import.meta.url)), '..', 'public');
for (const [path, contents] of makeSample()) {
  const target = join(publicDir, path);
  mkdirSync(dirname(target), { recursive: true });
  writeFileSync(target, contents);
  console.log(`wrote public/${path} (${contents.length} bytes)`);
}
