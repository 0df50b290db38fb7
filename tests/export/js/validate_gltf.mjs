// Validates glTF / GLB files with the Khronos glTF validator (npm
// gltf-validator, pinned in tools/package.json).
//
//   node validate_gltf.mjs FILE...
//
// Prints one JSON line per file: {"file", "errors", "warnings", "infos",
// "messages": [{code, severity, pointer, message}]}. Exits 0 when every file
// has zero errors, 1 when any has errors, 2 on bad usage or unreadable input.
// External resources are refused: the exports embed their buffer, so a file
// that references one is reported by the validator as an error.

import { readFile } from 'node:fs/promises';
import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

// The pinned tools live in tools/node_modules (scripts/setup.sh runs npm ci
// there); HEADEYE_TOOLS_DIR overrides where tools/ is.
const here = path.dirname(fileURLToPath(import.meta.url));
const toolsDir = process.env.HEADEYE_TOOLS_DIR || path.resolve(here, '../../../tools');
const require = createRequire(import.meta.url);
const validator = require(path.join(toolsDir, 'node_modules', 'gltf-validator'));

const files = process.argv.slice(2);
if (files.length === 0) {
  console.error('usage: node validate_gltf.mjs FILE...');
  process.exit(2);
}

let failed = false;
for (const file of files) {
  let bytes;
  try {
    bytes = new Uint8Array(await readFile(file));
  } catch (e) {
    console.error(`validate_gltf: cannot read ${file}: ${e.message}`);
    process.exit(2);
  }
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 0,  // Report every issue.
    externalResourceFunction: (uri) =>
      Promise.reject(new Error(`external resource ${uri} not allowed`)),
  });
  const issues = report.issues;
  console.log(JSON.stringify({
    file,
    errors: issues.numErrors,
    warnings: issues.numWarnings,
    infos: issues.numInfos,
    messages: issues.messages.map((m) => ({
      code: m.code, severity: m.severity, pointer: m.pointer, message: m.message,
    })),
  }));
  if (issues.numErrors > 0) failed = true;
}
process.exit(failed ? 1 : 0);
