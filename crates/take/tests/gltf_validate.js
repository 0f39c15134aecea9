// Validates a glTF file with the Khronos glTF Validator (npm `gltf-validator`), external
// buffers included; prints the validator's report as JSON and exits 1 when it has errors.
// usage: node gltf_validate.js NODE_MODULES_DIR FILE.gltf
"use strict";
const fs = require("fs");
const path = require("path");

const validator = require(path.join(process.argv[2], "gltf-validator"));
const file = process.argv[3];
const folder = path.dirname(file);

validator
  .validateBytes(new Uint8Array(fs.readFileSync(file)), {
    uri: path.basename(file),
    maxIssues: 0,
    externalResourceFunction: (uri) =>
      new Promise((resolve, reject) => {
        fs.readFile(path.join(folder, decodeURIComponent(uri)), (err, data) =>
          err ? reject(err.toString()) : resolve(new Uint8Array(data))
        );
      }),
  })
  .then((report) => {
    console.log(JSON.stringify(report, null, 1));
    // Not process.exit: it cuts a long report short on a pipe.
    process.exitCode = report.issues.numErrors > 0 ? 1 : 0;
  })
  .catch((error) => {
    console.error(error);
    process.exit(2);
  });
