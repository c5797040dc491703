// Loads MJCF files in MuJoCo 3.x (mujoco-js, the official WebAssembly build, 3.3.8) under Node and
// compares each with what MuJoCo 2.2.2 made of it (reference.json from write_reference_models):
// the same object counts and total mass, the same site positions at the keyframe, no warning,
// and a short simulation that stays finite.
//
//   node load_mjcf.mjs NODE_MODULES_DIR REFERENCE_JSON
//
// Exit status 0 when every file agrees, 1 otherwise, 77 (CTest's skip) when mujoco-js is absent.
// mujoco-js reports a load failure only by its C++ exception type, so on failure the 2.2.2 side
// (which gives the message) is where to look.

import fs from 'node:fs';
import path from 'node:path';
import {pathToFileURL} from 'node:url';

const kSkip = 77;
// Both versions compute site positions in double from the same numbers (written with 17 digits)
// by the same sequence of rotations: they agree to rounding, ~1e-15 on lever arms under 2 m.
const kPositionTolerance = 1e-12;
// A total mass is a sum of 15 given masses; its order may differ between versions.
const kMassRelativeTolerance = 1e-14;
const kSteps = 200;

const [modulesDir, referencePath] = process.argv.slice(2);
if (!modulesDir || !referencePath) {
  console.error('usage: node load_mjcf.mjs NODE_MODULES_DIR REFERENCE_JSON');
  process.exit(2);
}
const entry = path.join(modulesDir, 'mujoco-js', 'dist', 'mujoco_wasm.js');
if (!fs.existsSync(entry)) {
  console.log(`SKIPPED: mujoco-js is not installed in ${modulesDir} ` +
              '(bash scripts/setup.sh installs it there when npm is present)');
  process.exit(kSkip);
}

const printed = [];
const loadMujoco = (await import(pathToFileURL(entry).href)).default;
const mujoco = await loadMujoco({
  print: (text) => printed.push(text),
  printErr: (text) => printed.push(text),
});
const reference = JSON.parse(fs.readFileSync(referencePath, 'utf8'));
console.log(`MuJoCo ${mujoco.mj_versionString()} (mujoco-js) against MuJoCo ` +
            `${reference.mujoco_version}`);

let failures = 0;
const fail = (file, what) => {
  console.log(`FAIL ${file}: ${what}`);
  ++failures;
};

// Each model's folder goes into the virtual file system whole, so includes resolve as on disk.
let folderCount = 0;
function copyFolder(folder) {
  const virtual = `/models${folderCount++}`;
  mujoco.FS.mkdir(virtual);
  for (const name of fs.readdirSync(folder)) {
    if (name.endsWith('.xml')) {
      mujoco.FS.writeFile(`${virtual}/${name}`, fs.readFileSync(path.join(folder, name), 'utf8'));
    }
  }
  return virtual;
}

for (const expected of reference.models) {
  const file = expected.file;
  const failuresBefore = failures;
  const virtual = `${copyFolder(path.dirname(file))}/${path.basename(file)}`;
  printed.length = 0;
  let model, data;
  try {
    model = mujoco.MjModel.loadFromXML(virtual);
  } catch (error) {
    fail(file, `MuJoCo 3 refused it (${error && error.name ? error.name : error})`);
    continue;
  }
  try {
    for (const count of ['nbody', 'njnt', 'nq', 'nv', 'nu', 'nsite', 'nsensor', 'nkey', 'ngeom',
                         'ncam']) {
      if (model[count] !== expected[count]) {
        fail(file, `${count} is ${model[count]}, MuJoCo 2.2.2 has ${expected[count]}`);
      }
    }
    const mass = mujoco.mj_getTotalmass(model);
    if (Math.abs(mass - expected.total_mass) > kMassRelativeTolerance * expected.total_mass) {
      fail(file, `total mass ${mass}, MuJoCo 2.2.2 has ${expected.total_mass}`);
    }
    data = new mujoco.MjData(model);
    mujoco.mj_resetDataKeyframe(model, data, 0);
    mujoco.mj_forward(model, data);
    let worst = 0;
    for (const [name, p] of Object.entries(expected.sites_at_keyframe)) {
      const id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE.value, name);
      if (id < 0) {
        fail(file, `no site ${name}`);
        continue;
      }
      const x = data.site_xpos;
      const d = Math.hypot(x[3 * id] - p[0], x[3 * id + 1] - p[1], x[3 * id + 2] - p[2]);
      worst = Math.max(worst, d);
      if (!(d <= kPositionTolerance)) fail(file, `site ${name} is ${d} m from MuJoCo 2.2.2's`);
    }
    for (let step = 0; step < kSteps; ++step) mujoco.mj_step(model, data);
    const qpos = data.qpos;
    for (let k = 0; k < model.nq; ++k) {
      if (!Number.isFinite(qpos[k])) {
        fail(file, `qpos[${k}] is ${qpos[k]} after ${kSteps} steps`);
        break;
      }
    }
    const warnings = printed.filter((line) => /warning/i.test(line));
    if (warnings.length) fail(file, `MuJoCo 3 warned: ${[...new Set(warnings)].join(' | ')}`);
    console.log(`${failures > failuresBefore ? 'bad ' : 'ok  '} ${file}: ${model.nbody} bodies, ${model.nu} ` +
                `actuators, ${model.nsite} sites; sites within ${worst.toExponential(1)} m of ` +
                `MuJoCo 2.2.2's; ${kSteps} steps`);
  } finally {
    data?.delete();
    model.delete();
  }
}
if (reference.models.length === 0) fail(referencePath, 'no models listed');
process.exit(failures ? 1 : 0);
