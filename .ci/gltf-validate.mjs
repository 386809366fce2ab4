#!/usr/bin/env node
// Validates glTF 2.0 files (.gltf or .glb) with the Khronos glTF Validator.
//
//   node .ci/gltf-validate.mjs [--all] FILE...
//
// Prints one summary line per file (errors, warnings, infos, hints), then every error and
// warning message (with --all also infos and hints). Exit status: 0 when no file has errors,
// 1 when some file has errors, 2 for bad usage, an unreadable file, or no validator.
//
// The validator is the npm package `gltf-validator`, installed beside this script with
//
//   npm install --prefix .ci/node --no-save gltf-validator@2.0.0-dev.3.10
//
// How the package is found: this script builds a CommonJS `require` with createRequire and
// loads, in order,
//   1. .ci/node/node_modules/gltf-validator, by its path relative to this script (so it works
//      from any working directory and needs no environment);
//   2. the bare name `gltf-validator`, resolved by Node's ordinary CommonJS lookup, which
//      honours NODE_PATH (e.g. NODE_PATH=/somewhere/node_modules) and node_modules folders
//      above this script.
// (A plain ESM `import "gltf-validator"` would ignore NODE_PATH; that is why createRequire.)
//
// External resources (buffers and images referenced by relative URI from a .gltf) are read
// from beside the file; data: URIs need nothing.

import { createRequire } from "node:module";
import { readFile } from "node:fs/promises";
import path from "node:path";
import { fileURLToPath } from "node:url";

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(import.meta.url);

function loadValidator() {
  const candidates = [path.join(here, "node", "node_modules", "gltf-validator"), "gltf-validator"];
  const failures = [];
  for (const candidate of candidates) {
    try {
      return require(candidate);
    } catch (error) {
      failures.push(`${candidate}: ${error.code ?? error.message}`);
    }
  }
  console.error(
    "gltf-validate: cannot load the gltf-validator package (tried " + failures.join("; ") + ")\n" +
      "install it with: npm install --prefix .ci/node --no-save gltf-validator",
  );
  process.exit(2);
}

const SEVERITY = ["error", "warning", "info", "hint"];

async function validateFile(validator, file, showAll) {
  const bytes = new Uint8Array(await readFile(file));
  const directory = path.dirname(path.resolve(file));
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 0,
    writeTimestamp: false,
    externalResourceFunction: (uri) =>
      readFile(path.resolve(directory, decodeURIComponent(uri))).then((data) => new Uint8Array(data)),
  });
  const issues = report.issues;
  console.log(
    `${file}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ` +
      `${issues.numInfos} infos, ${issues.numHints} hints` +
      (report.validatorVersion ? ` (glTF Validator ${report.validatorVersion})` : ""),
  );
  for (const issue of issues.messages) {
    if (issue.severity <= 1 || showAll) {
      const where = issue.pointer ?? (issue.offset !== undefined ? `byte ${issue.offset}` : "");
      console.log(`  ${SEVERITY[issue.severity] ?? issue.severity} ${issue.code}${where ? ` at ${where}` : ""}: ${issue.message}`);
    }
  }
  return issues.numErrors;
}

const args = process.argv.slice(2);
const showAll = args.includes("--all");
const files = args.filter((a) => a !== "--all");
if (files.length === 0) {
  console.error("usage: node .ci/gltf-validate.mjs [--all] FILE...");
  process.exit(2);
}
const validator = loadValidator();
let withErrors = 0;
let unreadable = 0;
for (const file of files) {
  try {
    if ((await validateFile(validator, file, showAll)) > 0) {
      withErrors += 1;
    }
  } catch (error) {
    console.log(`${file}: cannot validate: ${error?.message ?? error}`);
    unreadable += 1;
  }
}
process.exit(unreadable > 0 ? 2 : withErrors > 0 ? 1 : 0);
