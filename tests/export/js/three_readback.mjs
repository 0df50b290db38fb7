// Loads an exported file with three.js (npm three, pinned in
// tools/package.json), the way a web engine would, and prints what three.js
// decoded, for the C++ test to compare with the model's frames.
//
//   node three_readback.mjs FILE.gltf|FILE.glb|FILE.bvh
//
// glTF and GLB go through GLTFLoader.parse, BVH through BVHLoader.parse, both
// from the file's bytes (no HTTP). Prints one JSON object:
//   {"loader": "GLTFLoader" | "BVHLoader",
//    "nodes": {NAME: {"parent": NAME | null, "position": [x, y, z]}},
//    "tracks": {NAME: {"times": [...], "yaw_deg": [...],
//                      "max_off_axis": m, "max_norm_error": e}}}
// for the head and eye nodes, where yaw_deg = 2 atan2(q.y, q.w) of each key's
// quaternion, max_off_axis the largest |q.x| or |q.z| (0 for a pure yaw) and
// max_norm_error the largest | |q| - 1 |. Positions are in the file's units
// (metres for glTF, centimetres for BVH). Exits 1 on a load error.

import { readFile } from 'node:fs/promises';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const toolsDir = process.env.HEADEYE_TOOLS_DIR || path.resolve(here, '../../../tools');
const threeDir = path.join(toolsDir, 'node_modules', 'three');

// Node 20 lacks the browser's ProgressEvent, which three's FileLoader (used
// by GLTFLoader for the embedded data: URI buffer) constructs while reading.
if (typeof globalThis.ProgressEvent === 'undefined') {
  globalThis.ProgressEvent = class ProgressEvent extends Event {
    constructor(type, init = {}) {
      super(type);
      this.lengthComputable = init.lengthComputable ?? false;
      this.loaded = init.loaded ?? 0;
      this.total = init.total ?? 0;
    }
  };
}

const load = (rel) => import(pathToFileURL(path.join(threeDir, rel)).href);
const { GLTFLoader } = await load('examples/jsm/loaders/GLTFLoader.js');
const { BVHLoader } = await load('examples/jsm/loaders/BVHLoader.js');

const JOINTS = ['head', 'leftEye', 'rightEye'];

function describeNodes(objects) {
  const nodes = {};
  for (const o of objects) {
    if (!JOINTS.includes(o.name)) continue;
    const parent = o.parent && JOINTS.includes(o.parent.name) ? o.parent.name : null;
    nodes[o.name] = { parent, position: o.position.toArray() };
  }
  return nodes;
}

function describeTracks(clip) {
  const tracks = {};
  for (const track of clip.tracks) {
    const [node, property] = track.name.split('.');
    if (property !== 'quaternion' || !JOINTS.includes(node)) continue;
    const v = track.values;
    const yaw = [];
    let offAxis = 0;
    let normError = 0;
    for (let i = 0; i < v.length; i += 4) {
      const [x, y, z, w] = [v[i], v[i + 1], v[i + 2], v[i + 3]];
      yaw.push((2 * Math.atan2(y, w) * 180) / Math.PI);
      offAxis = Math.max(offAxis, Math.abs(x), Math.abs(z));
      normError = Math.max(normError, Math.abs(Math.hypot(x, y, z, w) - 1));
    }
    tracks[node] = {
      times: Array.from(track.times),
      yaw_deg: yaw,
      max_off_axis: offAxis,
      max_norm_error: normError,
    };
  }
  return tracks;
}

async function readGltf(bytes) {
  const loader = new GLTFLoader();
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  const gltf = await new Promise((resolve, reject) => loader.parse(buffer, '', resolve, reject));
  if (gltf.animations.length !== 1) {
    throw new Error(`expected one animation, got ${gltf.animations.length}`);
  }
  const objects = [];
  gltf.scene.traverse((o) => objects.push(o));
  return {
    loader: 'GLTFLoader',
    animation: gltf.animations[0].name,
    nodes: describeNodes(objects),
    tracks: describeTracks(gltf.animations[0]),
  };
}

function readBvh(bytes) {
  const result = new BVHLoader().parse(new TextDecoder().decode(bytes));
  return {
    loader: 'BVHLoader',
    nodes: describeNodes(result.skeleton.bones),
    tracks: describeTracks(result.clip),
  };
}

const file = process.argv[2];
if (!file || process.argv.length !== 3) {
  console.error('usage: node three_readback.mjs FILE.gltf|FILE.glb|FILE.bvh');
  process.exit(2);
}
try {
  const bytes = await readFile(file);
  const out = path.extname(file).toLowerCase() === '.bvh' ? readBvh(bytes) : await readGltf(bytes);
  console.log(JSON.stringify(out));
} catch (e) {
  console.error(`three_readback: ${file}: ${e && e.stack ? e.stack : e}`);
  process.exit(1);
}
