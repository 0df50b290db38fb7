#!/usr/bin/env node
// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// An independent headeye.v1 client in Node.js: streams one clip (a single
// shift, or a gaze script with --script) from a headeye-server and prints it
// as CSV (or prints the plan as JSON). The same flags and the same CSV as
// examples/python/headeye_client.py, with numbers
// written exactly as the headeye CLI writes them (shortest round trip,
// shortest.mjs), so its output reads back to the doubles the server sent.
//
// Uses @grpc/grpc-js and @grpc/proto-loader (pinned in tools/package.json;
// scripts/setup.sh, or `cd tools && npm ci`, installs them), and loads
// proto/headeye/v1/headeye.proto at run time: no generated code.
//
//     NODE_PATH=tools/node_modules node examples/node/headeye_client.mjs \
//         --target 127.0.0.1:50051 --angle 55 --display-time 2.0 --fps 60 \
//         --mode paper
//
// Flags: --target HOST:PORT (default 127.0.0.1:50051), --angle DEG,
// --display-time S, --fps HZ (the three required without --script), --mode
// gaze_locked|paper|natural|unspecified (default gaze_locked), --script
// FILE.json (stream this headeye.v1.GazeScript, proto3 JSON, with
// SynthesizeScript instead of one shift), --model NAME (a model the server
// serves; for a script it replaces the script's own), --start-frame N
// (default 0; for a script it replaces the script's startFrame), --deadline
// S (default 30), --plan (print the plan instead of frames), --tls-ca FILE
// (PEM CA bundle: call the server over TLS), --tls-cert FILE and --tls-key
// FILE (a client certificate for mutual TLS, with --tls-ca), --proto-dir DIR
// (the directory holding headeye/v1/headeye.proto; default
// $HEADEYE_PROTO_DIR, else this checkout's proto/).
//
// Output: a header, then one line per frame,
// index,time_s,head_yaw_deg,eye_yaw_deg,gaze_yaw_deg,eye_phase,head_phase
// and for a script also
// head_pitch_deg,eye_pitch_deg,gaze_pitch_deg,eyelid_closure,target_index
// With --plan: the GazePlan as JSON with the .proto's field names, enums by
// name and every field present (a proto3 JSON parser reads it). Errors: one
// line on stderr, "headeye_client: CODE: message" for the server's, exit
// status 1; bad arguments exit 2.
//
// Like the headeye CLI, the client waits for the server within --deadline
// (client.waitForReady): a server that is still starting or restarting is
// waited for instead of failing at once, and one that accepts no connection
// in time is "UNAVAILABLE: could not connect to TARGET within the deadline of
// Ns". The call then runs with waitForReady and the rest of the deadline. It
// makes one call and does not resume a broken stream (the headeye CLI and
// the C++ client library do).

import fs from 'node:fs';
import {createRequire} from 'node:module';
import path from 'node:path';
import process from 'node:process';
import {fileURLToPath} from 'node:url';

import {formatShortest} from './shortest.mjs';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const HEADER =
    'index,time_s,head_yaw_deg,eye_yaw_deg,gaze_yaw_deg,eye_phase,head_phase';
const SCRIPT_HEADER = HEADER +
    ',head_pitch_deg,eye_pitch_deg,gaze_pitch_deg,eyelid_closure,target_index';
const MODES = {
  gaze_locked: 'SYNTHESIS_MODE_GAZE_LOCKED',
  natural: 'SYNTHESIS_MODE_NATURAL',
  paper: 'SYNTHESIS_MODE_PAPER',
  unspecified: 'SYNTHESIS_MODE_UNSPECIFIED',
};
const EXIT_FAILURE = 1;
const EXIT_USAGE = 2;

class UsageError extends Error {}

// A number as Python's float() takes it: decimal or exponent notation, or
// nan / inf / infinity with a sign. NaN and infinities are sent as they
// are; the server rejects them, naming the field.
function parseDouble(flag, text) {
  const t = text.trim();
  if (/^[+-]?(inf|infinity)$/i.test(t)) {
    return t.startsWith('-') ? -Infinity : Infinity;
  }
  if (/^[+-]?nan$/i.test(t)) return NaN;
  if (!/^[+-]?(\d+(\.\d*)?|\.\d+)(e[+-]?\d+)?$/i.test(t)) {
    throw new UsageError(`${flag}: must be a number; got '${text}'`);
  }
  return Number(t);
}

function parseArgs(argv) {
  const args = {
    target: '127.0.0.1:50051',
    mode: 'gaze_locked',
    startFrame: undefined,
    deadline: 30,
    plan: false,
    protoDir: process.env.HEADEYE_PROTO_DIR || path.join(HERE, '../../proto'),
  };
  const required = {
    '--angle': 'target yaw, degrees, [-90, 90]',
    '--display-time': 'how long the target is shown, seconds, (0, 60]',
    '--fps': 'output frame rate, Hz, (0, 1000]',
  };
  for (let i = 0; i < argv.length; ++i) {
    let flag = argv[i];
    let value;
    const eq = flag.indexOf('=');
    if (flag.startsWith('--') && eq > 0) {
      value = flag.slice(eq + 1);
      flag = flag.slice(0, eq);
    }
    const next = () => {
      if (value !== undefined) return value;
      if (i + 1 >= argv.length) {
        throw new UsageError(`${flag}: expected a value`);
      }
      return argv[++i];
    };
    switch (flag) {
      case '--target':
        args.target = next();
        break;
      case '--angle':
        args.angle = parseDouble(flag, next());
        break;
      case '--display-time':
        args.displayTime = parseDouble(flag, next());
        break;
      case '--fps':
        args.fps = parseDouble(flag, next());
        break;
      case '--mode': {
        const mode = next();
        if (!(mode in MODES)) {
          throw new UsageError(`--mode: must be one of ${
              Object.keys(MODES).sort().join(', ')}; got '${mode}'`);
        }
        args.mode = mode;
        break;
      }
      case '--start-frame': {
        const text = next().trim();
        const frame = /^[+-]?\d+$/.test(text) ? Number(text) : NaN;
        if (!(frame >= 0 && frame <= 0xffffffff)) {
          throw new UsageError(`--start-frame: must be a whole number in [0, ${
              0xffffffff}] (and < N); got '${text}'`);
        }
        args.startFrame = frame;
        break;
      }
      case '--deadline':
        args.deadline = parseDouble(flag, next());
        if (!(args.deadline > 0 && Number.isFinite(args.deadline))) {
          throw new UsageError('--deadline: must be > 0 seconds');
        }
        break;
      case '--plan':
        if (value !== undefined) throw new UsageError('--plan takes no value');
        args.plan = true;
        break;
      case '--proto-dir':
        args.protoDir = next();
        break;
      case '--script':
        args.script = next();
        break;
      case '--model':
        args.model = next();
        break;
      case '--tls-ca':
        args.tlsCa = next();
        break;
      case '--tls-cert':
        args.tlsCert = next();
        break;
      case '--tls-key':
        args.tlsKey = next();
        break;
      default:
        throw new UsageError(`unknown argument '${argv[i]}'`);
    }
  }
  if ((args.tlsCert === undefined) !== (args.tlsKey === undefined)) {
    throw new UsageError('--tls-cert and --tls-key go together');
  }
  if (args.tlsCert !== undefined && args.tlsCa === undefined) {
    throw new UsageError('--tls-cert: needs --tls-ca (mutual TLS is TLS)');
  }
  if (args.script !== undefined) {
    if (args.plan) throw new UsageError('--plan: not with --script');
    return args;
  }
  for (const [flag, what] of Object.entries(required)) {
    const key = {
      '--angle': 'angle',
      '--display-time': 'displayTime',
      '--fps': 'fps',
    }[flag];
    if (args[key] === undefined) {
      throw new UsageError(`${flag}: required (${what})`);
    }
  }
  return args;
}

// The npm packages, resolved the way Node resolves a CommonJS require: from
// node_modules folders above this file, then the folders in NODE_PATH.
function loadGrpc() {
  const require = createRequire(import.meta.url);
  try {
    return {
      grpc: require('@grpc/grpc-js'),
      protoLoader: require('@grpc/proto-loader'),
    };
  } catch (error) {
    throw new Error(
        `cannot load @grpc/grpc-js and @grpc/proto-loader (${
            error.message.split('\n')[0]}); install the pinned npm tools ` +
        '(scripts/setup.sh, or `cd tools && npm ci`) and run with ' +
        'NODE_PATH=<checkout>/tools/node_modules');
  }
}

function loadService(grpc, protoLoader, protoDir) {
  // keepCase: the .proto's field names; enums by name; defaults: every
  // field present in what is decoded (0 and "" included).
  const definition = protoLoader.loadSync('headeye/v1/headeye.proto', {
    includeDirs: [protoDir],
    keepCase: true,
    enums: String,
    longs: String,
    defaults: true,
    oneofs: true,
  });
  return {
    definition,
    Service: grpc.loadPackageDefinition(definition).headeye.v1.HeadEyeService,
  };
}

// lowerCamelCase of a .proto field name, proto3 JSON's name for it.
function jsonName(name) {
  return name.replace(/_([a-z0-9])/g, (_, c) => c.toUpperCase());
}

// The proto3 JSON `value` of message type `typeName` as the object
// grpc-js serializes (the .proto's field names, enums by name, 64-bit
// integers as strings), checked against the loaded .proto: an unknown
// field, or a value of the wrong kind, is a UsageError naming its path.
function fromProto3Json(definition, typeName, value, where) {
  if (value === null || typeof value !== 'object' || Array.isArray(value)) {
    throw new UsageError(`${where || 'the script'}: must be a JSON object`);
  }
  const type = definition[`headeye.v1.${typeName}`].type;
  const out = {};
  for (const [key, item] of Object.entries(value)) {
    const field =
        type.field.find((f) => f.name === key || jsonName(f.name) === key);
    const path = where ? `${where}.${key}` : key;
    if (!field) throw new UsageError(`${path}: no such field in ${typeName}`);
    const one = (v, p) => fieldValue(definition, field, v, p);
    if (field.label === 'LABEL_REPEATED') {
      if (!Array.isArray(item)) throw new UsageError(`${path}: must be a list`);
      out[field.name] = item.map((v, i) => one(v, `${path}[${i}]`));
    } else {
      out[field.name] = one(item, path);
    }
  }
  return out;
}

function fieldValue(definition, field, value, path) {
  const bad = (what) => new UsageError(`${path}: must be ${what}`);
  switch (field.type) {
    case 'TYPE_MESSAGE':
      return fromProto3Json(definition, field.typeName, value, path);
    case 'TYPE_ENUM': {
      const values = definition[`headeye.v1.${field.typeName}`].type.value;
      const known = values.find((v) => v.name === value || v.number === value);
      if (!known) throw bad(`one of ${values.map((v) => v.name).join(', ')}`);
      return known.name;
    }
    case 'TYPE_DOUBLE':
    case 'TYPE_FLOAT':
      if (typeof value === 'number') return value;
      if (value === 'NaN') return NaN;
      if (value === 'Infinity') return Infinity;
      if (value === '-Infinity') return -Infinity;
      if (typeof value === 'string' && value.trim() !== '' &&
          !Number.isNaN(Number(value))) {
        return Number(value);
      }
      throw bad('a number');
    case 'TYPE_UINT64':
    case 'TYPE_INT64':
      if ((typeof value === 'string' && /^-?\d+$/.test(value)) ||
          Number.isInteger(value)) {
        return String(value);
      }
      throw bad('a whole number (a string for 64 bits)');
    case 'TYPE_UINT32':
    case 'TYPE_INT32':
      if (Number.isInteger(value)) return value;
      if (typeof value === 'string' && /^-?\d+$/.test(value)) {
        return Number(value);
      }
      throw bad('a whole number');
    case 'TYPE_BOOL':
      if (typeof value !== 'boolean') throw bad('true or false');
      return value;
    case 'TYPE_STRING':
      if (typeof value !== 'string') throw bad('a string');
      return value;
    default:
      throw bad(`a ${field.type}, which this client does not read`);
  }
}

// The GazeScript in proto3 JSON at `file`, as a request object.
function readScript(definition, file) {
  let text;
  try {
    text = fs.readFileSync(file, 'utf8');
  } catch (error) {
    throw new UsageError(`--script: ${error.message}`);
  }
  let json;
  try {
    json = JSON.parse(text);
  } catch (error) {
    throw new UsageError(`--script: ${file}: not JSON: ${error.message}`);
  }
  try {
    return fromProto3Json(definition, 'GazeScript', json, '');
  } catch (error) {
    if (error instanceof UsageError) {
      throw new UsageError(`--script: ${file}: ${error.message}`);
    }
    throw error;
  }
}

// Plaintext, or TLS with the PEM files of --tls-ca (and --tls-cert and
// --tls-key for mutual TLS).
function channelCredentials(grpc, args) {
  if (args.tlsCa === undefined) return grpc.credentials.createInsecure();
  // grpc-js passes the target's host to TLS as the server name even when it
  // is an IP address (127.0.0.1), which Node answers with a deprecation
  // warning on stderr; the certificate is still checked against the IP.
  process.noDeprecation = true;
  const read = (flag, file) => {
    try {
      return fs.readFileSync(file);
    } catch (error) {
      throw new UsageError(`${flag}: ${error.message}`);
    }
  };
  return grpc.credentials.createSsl(
      read('--tls-ca', args.tlsCa),
      args.tlsKey === undefined ? null : read('--tls-key', args.tlsKey),
      args.tlsCert === undefined ? null : read('--tls-cert', args.tlsCert));
}

function frameRow(frame) {
  return [
    String(frame.index),
    formatShortest(frame.time_s),
    formatShortest(frame.head_yaw_deg),
    formatShortest(frame.eye_yaw_deg),
    formatShortest(frame.gaze_yaw_deg),
    // EYE_PHASE_SACCADE -> SACCADE, as the headeye CLI prints phases.
    frame.eye_phase.replace(/^EYE_PHASE_/, ''),
    frame.head_phase.replace(/^HEAD_PHASE_/, ''),
  ].join(',');
}

function scriptFrameRow(frame) {
  return [
    frameRow(frame),
    formatShortest(frame.head_pitch_deg),
    formatShortest(frame.eye_pitch_deg),
    formatShortest(frame.gaze_pitch_deg),
    formatShortest(frame.eyelid_closure),
    String(frame.target_index),
  ].join(',');
}

function statusName(grpc, code) {
  return Object.keys(grpc.status).find((name) => grpc.status[name] === code) ||
      `code ${code}`;
}

function fail(message, code) {
  process.stderr.write(`headeye_client: ${message}\n`);
  process.exitCode = code;
}

function main() {
  let args;
  try {
    args = parseArgs(process.argv.slice(2));
  } catch (error) {
    if (!(error instanceof UsageError)) throw error;
    fail(error.message, EXIT_USAGE);
    return;
  }
  let grpc, Service, definition;
  try {
    const loaded = loadGrpc();
    grpc = loaded.grpc;
    ({Service, definition} =
         loadService(grpc, loaded.protoLoader, args.protoDir));
  } catch (error) {
    fail(error.message, EXIT_FAILURE);
    return;
  }
  let request, credentials;
  try {
    credentials = channelCredentials(grpc, args);
    if (args.script !== undefined) {
      request = readScript(definition, args.script);
      if (args.startFrame !== undefined) request.start_frame = args.startFrame;
    } else {
      request = {
        angle_deg: args.angle,
        display_time_s: args.displayTime,
        fps: args.fps,
        mode: MODES[args.mode],
        start_frame: args.startFrame || 0,
      };
    }
  } catch (error) {
    if (!(error instanceof UsageError)) throw error;
    fail(error.message, EXIT_USAGE);
    return;
  }
  if (args.model !== undefined) request.model = args.model;
  const client = new Service(args.target, credentials);
  const deadline = Date.now() + args.deadline * 1000;
  client.waitForReady(deadline, (error) => {
    if (error) {
      fail(`UNAVAILABLE: could not connect to ${args.target} within the ` +
           `deadline of ${args.deadline}s`, EXIT_FAILURE);
      client.close();
      return;
    }
    callServer(grpc, client, args, request, deadline);
  });
}

// The one call, on a connected client; `deadline` in ms since the epoch.
function callServer(grpc, client, args, request, deadline) {
  const options = {deadline};
  // Should the connection drop before the call starts, the call waits for
  // the next one (within the deadline) instead of failing.
  const metadata = new grpc.Metadata({waitForReady: true});
  const rpcError = (error) => {
    fail(`${statusName(grpc, error.code)}: ${error.details}`, EXIT_FAILURE);
  };

  if (args.plan) {
    client.Plan(request, metadata, options, (error, plan) => {
      if (error) {
        rpcError(error);
      } else {
        process.stdout.write(JSON.stringify(plan, null, 2) + '\n');
      }
      client.close();
    });
    return;
  }

  const script = args.script !== undefined;
  const call = script ? client.SynthesizeScript(request, metadata, options) :
                        client.Synthesize(request, metadata, options);
  // Lines are handed to stdout in blocks; when the pipe is full the stream
  // is paused (HTTP/2 flow control then slows the server) until it drains.
  let pending = '';
  let headerWritten = false;
  let finished = false;
  const flush = () => {
    if (pending === '') return;
    const ok = process.stdout.write(pending);
    pending = '';
    if (!ok) {
      call.pause();
      process.stdout.once('drain', () => call.resume());
    }
  };
  process.stdout.on('error', (error) => {
    // The reader went away (e.g. `| head`): stop the call, exit 1.
    if (!finished) {
      finished = true;
      call.cancel();
      client.close();
    }
    if (error.code !== 'EPIPE') fail(error.message, EXIT_FAILURE);
    process.exitCode = EXIT_FAILURE;
  });
  // A shift streams HeadEyeFrames, a script FrameChunks of them.
  call.on('data', (message) => {
    if (!headerWritten) {
      // With the first frame, so a call rejected up front prints nothing
      // but its error.
      pending += (script ? SCRIPT_HEADER : HEADER) + '\n';
      headerWritten = true;
    }
    if (script) {
      for (const frame of message.frames) pending += scriptFrameRow(frame) + '\n';
    } else {
      pending += frameRow(message) + '\n';
    }
    if (pending.length >= 1 << 16) flush();
  });
  call.on('error', (error) => {
    if (finished) return;
    finished = true;
    flush();
    rpcError(error);
    client.close();
  });
  call.on('end', () => {
    if (finished) return;
    finished = true;
    flush();
    client.close();
  });
}

main();
