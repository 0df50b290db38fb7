// Reads an exported file back the way an engine would and prints every
// rotation key as three.js decoded it, for the C++ rig tests to compare with
// rest * delta:
//
//   node rig_readback.mjs FILE.gltf|FILE.glb|FILE.bvh|FILE.vrma
//
// glTF and GLB through three's GLTFLoader, BVH through its BVHLoader, VRMA
// through GLTFLoader with @pixiv/three-vrm-animation's
// VRMAnimationLoaderPlugin (all pinned in tools/package.json). Prints one
// JSON object:
//   {"loader": ..., "nodes": {NAME: {"parent": NAME|null, "rest": [x,y,z,w]}},
//    "tracks": {NAME: {"times": [...], "values": [x,y,z,w, ...]}},
//    "expressions": {NAME: {"times": [...], "values": [...]}}}   (VRMA only)
// where a VRMA's tracks are keyed by humanoid bone name (head, leftEye, ...)
// as the plugin gives them, and the other formats' by node or bone name.
// Exits 1 on a load error.

import { readFile } from 'node:fs/promises';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const toolsDir = process.env.HEADEYE_TOOLS_DIR || path.resolve(here, '../../../tools');
const modules = path.join(toolsDir, 'node_modules');

// Node 20 lacks the browser's ProgressEvent, which three's FileLoader
// constructs while reading an embedded data: URI buffer.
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

const load = (rel) => import(pathToFileURL(path.join(modules, rel)).href);
const { GLTFLoader } = await load('three/examples/jsm/loaders/GLTFLoader.js');
const { BVHLoader } = await load('three/examples/jsm/loaders/BVHLoader.js');
const { VRMAnimationLoaderPlugin } = await load(
  '@pixiv/three-vrm-animation/lib/three-vrm-animation.module.js');

function describeNodes(objects) {
  const nodes = {};
  for (const o of objects) {
    if (!o.name) continue;
    nodes[o.name] = {
      parent: o.parent && o.parent.name ? o.parent.name : null,
      rest: o.quaternion.toArray(),
    };
  }
  return nodes;
}

function describeTracks(tracks, property) {
  const out = {};
  for (const track of tracks) {
    const dot = track.name.lastIndexOf('.');
    const node = track.name.slice(0, dot);
    if (property && track.name.slice(dot + 1) !== property) continue;
    out[node] = { times: Array.from(track.times), values: Array.from(track.values) };
  }
  return out;
}

async function parseGltf(bytes, plugin) {
  const loader = new GLTFLoader();
  if (plugin) loader.register((parser) => new VRMAnimationLoaderPlugin(parser));
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  return new Promise((resolve, reject) => loader.parse(buffer, '', resolve, reject));
}

async function readGltf(bytes) {
  const gltf = await parseGltf(bytes, false);
  if (gltf.animations.length !== 1) {
    throw new Error(`expected one animation, got ${gltf.animations.length}`);
  }
  const objects = [];
  gltf.scene.traverse((o) => objects.push(o));
  // The node rests as loaded, before any animation is applied.
  return {
    loader: 'GLTFLoader',
    nodes: describeNodes(objects),
    tracks: describeTracks(gltf.animations[0].tracks, 'quaternion'),
  };
}

function readBvh(bytes) {
  const result = new BVHLoader().parse(new TextDecoder().decode(bytes));
  return {
    loader: 'BVHLoader',
    nodes: describeNodes(result.skeleton.bones),
    tracks: describeTracks(result.clip.tracks, 'quaternion'),
  };
}

async function readVrma(bytes) {
  const gltf = await parseGltf(bytes, true);
  const animations = gltf.userData.vrmAnimations;
  if (!animations || animations.length !== 1) {
    throw new Error(`expected one VRM animation, got ${animations ? animations.length : 0}`);
  }
  const a = animations[0];
  const objects = [];
  gltf.scene.traverse((o) => objects.push(o));
  const tracks = {};
  for (const [bone, track] of a.humanoidTracks.rotation.entries()) {
    tracks[bone] = { times: Array.from(track.times), values: Array.from(track.values) };
  }
  const expressions = {};
  for (const [name, track] of a.expressionTracks.preset.entries()) {
    expressions[name] = { times: Array.from(track.times), values: Array.from(track.values) };
  }
  return {
    loader: 'VRMAnimationLoaderPlugin',
    nodes: describeNodes(objects),
    tracks,
    expressions,
    translations: Array.from(a.humanoidTracks.translation.keys()),
  };
}

const file = process.argv[2];
if (!file || process.argv.length !== 3) {
  console.error('usage: node rig_readback.mjs FILE.gltf|FILE.glb|FILE.bvh|FILE.vrma');
  process.exit(2);
}
try {
  const bytes = await readFile(file);
  const ext = path.extname(file).toLowerCase();
  const out = ext === '.bvh' ? readBvh(bytes)
    : ext === '.vrma' ? await readVrma(bytes)
    : await readGltf(bytes);
  console.log(JSON.stringify(out));
} catch (e) {
  console.error(`rig_readback: ${file}: ${e && e.stack ? e.stack : e}`);
  process.exit(1);
}
