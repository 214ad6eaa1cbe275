#!/usr/bin/env node
// Validates .gltf/.glb files with the Khronos glTF validator (npm library installed by
// scripts/install-deps.sh under .tools/gltf-validator; TOFIR_GLTF_VALIDATOR overrides where).
//   node tests/tools/validate_gltf.js FILE...
// Prints each report as JSON on stdout. Exit status: 0 when no file has errors, 1 when one has,
// 2 when the validator is missing or a file cannot be read.
'use strict';

const fs = require('fs');
const path = require('path');

const files = process.argv.slice(2);
if (files.length === 0) {
  console.error('usage: node tests/tools/validate_gltf.js FILE...');
  process.exit(2);
}

const modulePath = process.env.TOFIR_GLTF_VALIDATOR ||
    path.resolve(__dirname, '..', '..', '.tools', 'gltf-validator', 'node_modules', 'gltf-validator');
let validator;
try {
  validator = require(modulePath);
} catch (e) {
  console.error(`validate_gltf: the Khronos glTF validator is not installed at ${modulePath}; ` +
                'run scripts/install-deps.sh');
  process.exit(2);
}

// External resources are read only from the asset's own folder (as tofir's importer does).
function externalResource(folder) {
  return (uri) => new Promise((resolve, reject) => {
    const p = path.resolve(folder, decodeURIComponent(uri));
    if (path.relative(folder, p).startsWith('..') || path.isAbsolute(path.relative(folder, p))) {
      reject(`${uri} lies outside ${folder}`);
      return;
    }
    fs.readFile(p, (err, data) => (err ? reject(err.toString()) : resolve(data)));
  });
}

async function main() {
  let failed = false;
  for (const file of files) {
    let bytes;
    try {
      bytes = fs.readFileSync(file);
    } catch (e) {
      console.error(`validate_gltf: cannot read ${file}: ${e.message}`);
      process.exit(2);
    }
    const report = await validator.validateBytes(new Uint8Array(bytes), {
      uri: path.basename(file),
      maxIssues: 0,
      writeTimestamp: false,
      externalResourceFunction: externalResource(path.dirname(path.resolve(file))),
    });
    console.log(JSON.stringify(report, null, 2));
    if (report.issues.numErrors > 0) {
      failed = true;
      console.error(`validate_gltf: ${file}: ${report.issues.numErrors} error(s)`);
    }
  }
  process.exit(failed ? 1 : 0);
}

main().catch((e) => {
  console.error(`validate_gltf: ${e}`);
  process.exit(2);
});
