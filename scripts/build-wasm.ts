/**
 * Compiles the WebAssembly kernels of src/wasm (AssemblyScript) and writes each as a TypeScript
 * module of its bytes in base64 beside its user (src/geometry/subdivide/wasm.generated.ts), so
 * that Node, Vitest and Vite load it alike, by a dynamic import (in a bundle, a chunk of its
 * own, fetched on first use). The generated
 * file is not committed: npm's build, test, dev and bench scripts run this first. It names the
 * hash of what it was made from (source, flags, compiler version), and is not made again while
 * that is the same: compiling takes about 10 s here.
 *
 *   npx tsx scripts/build-wasm.ts
 */

import { createHash } from 'node:crypto';
import { readFileSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');

interface Kernel {
  source: string;
  output: string;
  exportName: string;
}

const KERNELS: Kernel[] = [
  {
    source: 'src/wasm/subdivide.ts',
    output: 'src/geometry/subdivide/wasm.generated.ts',
    exportName: 'SUBDIVIDE_WASM_BASE64',
  },
];

/**
 * Memory is the caller's (one per set of buffers, never grown); no runtime, as the kernels
 * allocate nothing; no bounds assertions, as the caller lays the memory out.
 */
const FLAGS = ['-O3', '--runtime', 'stub', '--noAssert', '--importMemory', '--enable', 'simd'];

async function compile(kernel: Kernel): Promise<Uint8Array> {
  // Loaded only to compile: the compiler and Binaryen take seconds to load.
  const { default: asc } = await import('assemblyscript/asc');
  let binary: Uint8Array | null = null;
  const stderr: string[] = [];
  const { error } = await asc.main([join(root, kernel.source), ...FLAGS, '--outFile', 'out.wasm'], {
    writeFile(name, contents) {
      if (name.endsWith('.wasm') && typeof contents !== 'string') binary = contents;
    },
    stderr: {
      write(chunk: string | Uint8Array) {
        stderr.push(typeof chunk === 'string' ? chunk : new TextDecoder().decode(chunk));
        return true;
      },
    },
  });
  if (error || binary === null) {
    throw new Error(`build-wasm: ${kernel.source} did not compile\n${stderr.join('')}`);
  }
  return binary;
}

const compilerVersion = (
  JSON.parse(readFileSync(join(root, 'node_modules/assemblyscript/package.json'), 'utf8')) as {
    version: string;
  }
).version;

function readOrEmpty(path: string): string {
  try {
    return readFileSync(path, 'utf8');
  } catch {
    return '';
  }
}

for (const kernel of KERNELS) {
  const path = join(root, kernel.output);
  const hash = createHash('sha256')
    .update(readFileSync(join(root, kernel.source)))
    .update(FLAGS.join(' '))
    .update(compilerVersion)
    .digest('hex');
  const stamp = `// From ${kernel.source}, hash ${hash}: generated, do not edit, do not commit.\n`;
  if (readOrEmpty(path).startsWith(stamp)) {
    console.log(`build-wasm: ${kernel.output} is up to date`);
    continue;
  }
  const binary = await compile(kernel);
  const base64 = Buffer.from(binary).toString('base64');
  writeFileSync(path, `${stamp}export const ${kernel.exportName} =\n  '${base64}';\n`);
  console.log(`build-wasm: ${kernel.output} (${binary.length} bytes)`);
}
