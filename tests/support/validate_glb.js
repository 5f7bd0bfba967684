// Runs the Khronos glTF validator (npm package gltf-validator) on a .glb:
// prints its counts and first messages as one JSON line; exit 0 when it
// reports no error, 1 when it does, 2 when it cannot run.
const validator = require('gltf-validator');
const fs = require('fs');
const bytes = new Uint8Array(fs.readFileSync(process.argv[2]));
validator.validateBytes(bytes).then((report) => {
  const i = report.issues;
  console.log(JSON.stringify({errors: i.numErrors, warnings: i.numWarnings, messages: i.messages.slice(0, 5)}));
  process.exit(i.numErrors ? 1 : 0);
}).catch((e) => {
  console.error(String(e));
  process.exit(2);
});
