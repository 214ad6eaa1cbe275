#!/usr/bin/env node
// Reads a `tofir export-mcap` file back with independent readers from npm (installed by
// scripts/install-deps.sh under .tools/mcap-readers; TOFIR_MCAP_READERS overrides where):
// @mcap/core (records, CRCs, summary), @foxglove/rosmsg (the schemas' definitions, compared with
// @foxglove/rosmsg-msgs-common's ROS 2 Humble ones) and @foxglove/rosmsg2-serialization (every
// message decoded, its bytes consumed exactly and written back identically). Every message is
// then checked against the folder it came from, read here on its own: PNGs decoded with
// node's zlib, calibration.yaml, the PLY headers, labels.json, timeline.json / manifest.json.
//   node tests/tools/check_mcap.js --folder DIR --mcap FILE [--gt-images]
// Prints a JSON summary (messages per topic, file size). Exit status: 0 all checks pass, 1 a
// check fails, 77 the npm readers are missing (a ctest SKIP_RETURN_CODE), 2 bad arguments.
'use strict';

const fs = require('fs');
const path = require('path');
const zlib = require('zlib');
const { createRequire } = require('module');

const kSkip = 77;

function parseArgs(argv) {
  const args = { gtImages: false };
  for (let i = 0; i < argv.length; ++i) {
    if (argv[i] === '--folder') args.folder = argv[++i];
    else if (argv[i] === '--mcap') args.mcap = argv[++i];
    else if (argv[i] === '--gt-images') args.gtImages = true;
    else throw new Error(`unknown argument ${argv[i]}`);
  }
  if (!args.folder || !args.mcap) throw new Error('--folder and --mcap are required');
  return args;
}

function loadReaders() {
  const dir = process.env.TOFIR_MCAP_READERS ||
      path.resolve(__dirname, '..', '..', '.tools', 'mcap-readers');
  try {
    const req = createRequire(path.join(dir, 'package.json'));
    return {
      mcap: req('@mcap/core'),
      crc: req('@foxglove/crc'),
      rosmsg: req('@foxglove/rosmsg'),
      serialization: req('@foxglove/rosmsg2-serialization'),
      common: req('@foxglove/rosmsg-msgs-common'),
    };
  } catch (e) {
    console.error(`check_mcap: the npm MCAP readers are not installed in ${dir} ` +
                  `(${e.message.split('\n')[0]}); run scripts/install-deps.sh`);
    process.exit(kSkip);
  }
}

let failures = 0;
function check(ok, what) {
  if (!ok) {
    ++failures;
    if (failures <= 30) console.error(`check_mcap: FAIL: ${what}`);
  }
}
function near(a, b, tol) { return Math.abs(a - b) <= tol; }

// ---- The folder, read independently of tofir ----

// OpenCV FileStorage YAML as tofir writes it: nested maps by indentation, "- item" lists and
// "data: [ ... ]" number arrays that may span lines. Returns {path -> value}.
function readOpenCvYaml(file) {
  const out = {};
  const stack = [];
  const lines = fs.readFileSync(file, 'utf8').split('\n');
  for (let i = 0; i < lines.length; ++i) {
    const line = lines[i];
    if (/^\s*(#|%|---|$)/.test(line)) continue;
    const item = /^(\s*)- (\S+)\s*$/.exec(line);
    if (item) {
      const key = stack.map((s) => s.key).join('.');
      (out[key] = out[key] || []).push(item[2]);
      continue;
    }
    const m = /^(\s*)([A-Za-z_][\w]*):\s*(.*)$/.exec(line);
    if (!m) continue;
    const indent = m[1].length;
    while (stack.length && stack[stack.length - 1].indent >= indent) stack.pop();
    stack.push({ indent, key: m[2] });
    let value = m[3];
    if (value.startsWith('[')) {
      while (!value.includes(']')) value += ' ' + lines[++i];
      out[stack.map((s) => s.key).join('.')] =
          value.replace(/[[\]]/g, '').split(',').map((s) => Number(s.trim()));
    } else if (value !== '' && !value.startsWith('!!')) {
      out[stack.map((s) => s.key).join('.')] = value;
    }
  }
  return out;
}

// A PNG decoded: {width, height, bitDepth, colorType, channels, data} with 16-bit samples
// turned little-endian (as sensor_msgs/Image with is_bigendian 0 holds them).
function decodePng(file) {
  const buf = fs.readFileSync(file);
  let at = 8;
  let ihdr;
  const idat = [];
  while (at < buf.length) {
    const length = buf.readUInt32BE(at);
    const type = buf.toString('latin1', at + 4, at + 8);
    const body = buf.subarray(at + 8, at + 8 + length);
    if (type === 'IHDR') ihdr = body;
    if (type === 'IDAT') idat.push(body);
    at += 12 + length;
  }
  const width = ihdr.readUInt32BE(0), height = ihdr.readUInt32BE(4);
  const bitDepth = ihdr[8], colorType = ihdr[9];
  if (ihdr[12] !== 0) throw new Error(`${file}: interlaced PNG`);
  const channels = { 0: 1, 2: 3, 4: 2, 6: 4 }[colorType];
  const bpp = channels * bitDepth / 8;
  const stride = width * bpp;
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const data = Buffer.alloc(stride * height);
  for (let y = 0; y < height; ++y) {
    const filter = raw[y * (stride + 1)];
    const src = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    const row = data.subarray(y * stride, (y + 1) * stride);
    const up = y > 0 ? data.subarray((y - 1) * stride, y * stride) : Buffer.alloc(stride);
    for (let x = 0; x < stride; ++x) {
      const a = x >= bpp ? row[x - bpp] : 0, b = up[x], c = x >= bpp ? up[x - bpp] : 0;
      let p;
      if (filter === 0) p = 0;
      else if (filter === 1) p = a;
      else if (filter === 2) p = b;
      else if (filter === 3) p = (a + b) >> 1;
      else {
        const pa = Math.abs(b - c), pb = Math.abs(a - c), pc = Math.abs(a + b - 2 * c);
        p = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      row[x] = (src[x] + p) & 0xff;
    }
  }
  if (bitDepth === 16) data.swap16();
  return { width, height, bitDepth, colorType, channels, data };
}

function readPly(file) {
  const buf = fs.readFileSync(file);
  const end = buf.indexOf('end_header\n');
  const header = buf.toString('latin1', 0, end).split('\n');
  const sizes = { float: 4, float32: 4, double: 8, float64: 8, uchar: 1, uint8: 1, char: 1,
                  int8: 1, short: 2, int16: 2, ushort: 2, uint16: 2, int: 4, int32: 4, uint: 4,
                  uint32: 4 };
  let count = 0, stride = 0;
  const names = [];
  for (const line of header) {
    const w = line.trim().split(/\s+/);
    if (w[0] === 'element' && w[1] === 'vertex') count = Number(w[2]);
    if (w[0] === 'property') { names.push(w[2]); stride += sizes[w[1]]; }
  }
  const body = buf.subarray(end + 'end_header\n'.length);
  return { count, stride, names, rows: body.subarray(0, count * stride) };
}

// R = Rz(yaw) Ry(pitch) Rx(roll), row-major (core/math.h).
function rotationFromRpyDeg([r, p, y]) {
  const [cr, sr, cp, sp, cy, sy] = [r, p, y].flatMap((d) => {
    const a = d * Math.PI / 180; return [Math.cos(a), Math.sin(a)];
  });
  return [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
          sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
          -sp, cp * sr, cp * cr];
}
function rotationFromQuaternion({ x, y, z, w }) {
  return [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
          2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
          2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)];
}
function transpose(R) { return [R[0], R[3], R[6], R[1], R[4], R[7], R[2], R[5], R[8]]; }
function multiply(A, B) {
  const C = [];
  for (let r = 0; r < 3; ++r) {
    for (let c = 0; c < 3; ++c) C.push(A[3 * r] * B[c] + A[3 * r + 1] * B[3 + c] + A[3 * r + 2] * B[6 + c]);
  }
  return C;
}
function apply(R, v) { return [0, 1, 2].map((r) => R[3 * r] * v[0] + R[3 * r + 1] * v[1] + R[3 * r + 2] * v[2]); }
// The rotation vector (axis times angle) of R.
function rotationVector(R) {
  const angle = Math.acos(Math.min(1, Math.max(-1, (R[0] + R[4] + R[8] - 1) / 2)));
  if (angle < 1e-12) return [0, 0, 0];
  const s = angle / (2 * Math.sin(angle));
  return [(R[7] - R[5]) * s, (R[2] - R[6]) * s, (R[3] - R[1]) * s];
}
function sameRotation(a, b) { return a.every((v, i) => near(v, b[i], 1e-9)); }

function stampNs(t) { return BigInt(t.sec) * 1000000000n + BigInt(t.nanosec); }
function secondsToNs(s) { return BigInt(Math.round(s * 1e9)); }

// The frames of the folder: [{index, dir, timeS, exposures: {sensor: startS}}].
function folderFrames(folder) {
  const manifest = path.join(folder, 'manifest.json');
  if (fs.existsSync(manifest)) {
    return { dataset: true, frames: JSON.parse(fs.readFileSync(manifest, 'utf8')).frames.map(
        (f) => ({ index: f.index, dir: path.join(folder, f.dir), timeS: f.time_s, exposures: {} })) };
  }
  const timeline = JSON.parse(fs.readFileSync(path.join(folder, 'timeline.json'), 'utf8'));
  return { dataset: false, frames: timeline.map((f) => ({
    index: f.frame, dir: path.join(folder, 'frames', String(f.frame).padStart(6, '0')),
    timeS: f.time_s,
    exposures: Object.fromEntries(f.exposures.map((e) => [e.sensor, e.start_s])) })) };
}

// What each frame must have put on which topic: {topic -> [expectation per message]}.
function expectedMessages(folder, gtImages) {
  const { dataset, frames } = folderFrames(folder);
  const expected = {};
  const add = (topic, e) => (expected[topic] = expected[topic] || []).push(e);
  let lastStatic = null;
  const poses = frames.map((f) => JSON.parse(fs.readFileSync(path.join(f.dir, 'labels.json'),
                                                              'utf8')).rig_in_world);
  frames.forEach((f, k) => {
    const cal = readOpenCvYaml(path.join(f.dir, 'calibration.yaml'));
    const sensors = cal.sensors;
    const frameNs = secondsToNs(f.timeS);
    const sensorNs = (s) => secondsToNs(f.exposures[s] !== undefined ? f.exposures[s] : f.timeS);
    const staticKey = JSON.stringify(sensors.map((s) => [cal[`true.${s}.R.data`],
                                                         cal[`true.${s}.t.data`]]));
    if (staticKey !== lastStatic) {
      lastStatic = staticKey;
      add('/tf_static', { kind: 'tf_static', k, frameNs, cal, sensors });
    }
    add('/tf', { kind: 'tf', k, frameNs, pose: poses[k] });
    if (!dataset && frames.length >= 2) {
      const a = Math.max(k - 1, 0), b = Math.min(k + 1, frames.length - 1);
      add('/odom', { kind: 'odom', k, frameNs, pose: poses[k], before: poses[a], after: poses[b],
                     dt: frames[b].timeS - frames[a].timeS });
    }
    add('/ground_truth/labels', { kind: 'json', k, frameNs, file: path.join(f.dir, 'labels.json') });
    const detections = path.join(f.dir, 'detections.json');
    if (fs.existsSync(detections)) {
      add('/detector/detections', { kind: 'json', k, frameNs, file: detections });
    }
    const byLength = [...sensors].sort((a, b) => b.length - a.length);
    const seen = new Set();
    const scan = (dir, prefix) => {
      for (const name of fs.readdirSync(dir).sort()) {
        const m = /^(.*)\.(png|ply)$/.exec(name);
        if (!m) continue;
        const sensor = byLength.find((s) => m[1].startsWith(`${s}_`));
        const product = prefix + m[1].slice(sensor.length + 1);
        seen.add(sensor);
        add(`/${sensor}/${product}`, { kind: m[2], k, frameNs, sensorNs: sensorNs(sensor),
                                       sensor, product, file: path.join(dir, name) });
      }
    };
    scan(f.dir, '');
    if (gtImages && fs.existsSync(path.join(f.dir, 'gt'))) scan(path.join(f.dir, 'gt'), 'gt/');
    for (const s of sensors) {
      if (seen.has(s)) add(`/${s}/camera_info`, { kind: 'camera_info', k, frameNs,
                                                  sensorNs: sensorNs(s), sensor: s, cal });
    }
  });
  return { dataset, frames, expected };
}

// ---- Checks of one decoded message against what the folder says ----

function checkHeader(msg, e, frameId, ns, dataset, what) {
  check(msg.header.frame_id === frameId, `${what}: frame_id ${msg.header.frame_id}`);
  check(stampNs(msg.header.stamp) === ns, `${what}: stamp ${stampNs(msg.header.stamp)} != ${ns}`);
}

function checkImage(msg, e, what) {
  const png = decodePng(e.file);
  const mm = e.product.endsWith('_mm');
  const encoding = png.colorType === 2 ? 'rgb8' : png.bitDepth === 8 ? 'mono8' : mm ? '16UC1' : 'mono16';
  check(msg.width === png.width && msg.height === png.height,
        `${what}: ${msg.width}x${msg.height} vs PNG ${png.width}x${png.height}`);
  check(msg.encoding === encoding, `${what}: encoding ${msg.encoding}, PNG says ${encoding}`);
  check(msg.step === png.width * png.channels * png.bitDepth / 8, `${what}: step ${msg.step}`);
  check(msg.is_bigendian === 0, `${what}: is_bigendian`);
  check(Buffer.from(msg.data).equals(png.data), `${what}: pixels differ from the PNG`);
}

function checkCloud(msg, e, what) {
  const ply = readPly(e.file);
  check(msg.width === ply.count && msg.height === 1, `${what}: ${msg.width} points vs PLY ${ply.count}`);
  check(msg.point_step === ply.stride && msg.row_step === ply.count * ply.stride, `${what}: steps`);
  const names = msg.fields.map((f) => f.name);
  const plyNames = ply.names.map((n) => (n === 'amplitude' ? 'intensity' : n));
  check(JSON.stringify(names) === JSON.stringify(plyNames), `${what}: fields ${names}`);
  for (const axis of ['x', 'y', 'z']) {
    const f = msg.fields.find((g) => g.name === axis);
    check(f && f.datatype === 7 && f.count === 1, `${what}: ${axis} is not one float32`);
  }
  check(Buffer.from(msg.data).equals(ply.rows), `${what}: point data differs from the PLY`);
}

function checkCameraInfo(msg, e, what) {
  const s = e.sensor, cal = e.cal;
  const K = cal[`true.${s}.K.data`], D = cal[`true.${s}.distortion.data`];
  check(msg.width === Number(cal[`true.${s}.image_width`]) &&
        msg.height === Number(cal[`true.${s}.image_height`]), `${what}: size`);
  check(msg.distortion_model === 'plumb_bob', `${what}: distortion model`);
  check(Array.from(msg.k).every((v, i) => v === K[i]), `${what}: K ${Array.from(msg.k)} != ${K}`);
  check(Array.from(msg.d).length === 5 && Array.from(msg.d).every((v, i) => v === D[i]),
        `${what}: D`);
  check(Array.from(msg.r).every((v, i) => v === [1, 0, 0, 0, 1, 0, 0, 0, 1][i]), `${what}: R`);
  const P = [K[0], K[1], K[2], 0, K[3], K[4], K[5], 0, K[6], K[7], K[8], 0];
  check(Array.from(msg.p).every((v, i) => v === P[i]), `${what}: P`);
}

function checkTfStatic(msg, e, what) {
  const children = msg.transforms.map((t) => t.child_frame_id);
  check(JSON.stringify(children) === JSON.stringify(e.sensors.map((s) => `${s}_optical_frame`)),
        `${what}: children ${children}`);
  msg.transforms.forEach((t, i) => {
    const s = e.sensors[i];
    check(t.header.frame_id === 'rig', `${what}: parent ${t.header.frame_id}`);
    check(stampNs(t.header.stamp) === e.frameNs, `${what}: stamp`);
    const T = e.cal[`true.${s}.t.data`];
    const tr = t.transform.translation;
    check(near(tr.x, T[0], 1e-12) && near(tr.y, T[1], 1e-12) && near(tr.z, T[2], 1e-12),
          `${what}: ${s} translation`);
    check(sameRotation(rotationFromQuaternion(t.transform.rotation), e.cal[`true.${s}.R.data`]),
          `${what}: ${s} rotation`);
  });
}

function checkRigPose(position, orientation, e, what) {
  const t = e.pose.t_m;
  check(near(position.x, t[0], 1e-9) && near(position.y, t[1], 1e-9) && near(position.z, t[2], 1e-9),
        `${what}: position`);
  check(sameRotation(rotationFromQuaternion(orientation), rotationFromRpyDeg(e.pose.rpy_deg)),
        `${what}: orientation`);
}

// Central differences of the neighbouring poses, in the rig frame (REP 105).
function checkTwist(twist, e, what) {
  const R = rotationFromRpyDeg(e.pose.rpy_deg);
  const vWorld = [0, 1, 2].map((i) => (e.after.t_m[i] - e.before.t_m[i]) / e.dt);
  const v = apply(transpose(R), vWorld);
  const w = rotationVector(multiply(transpose(rotationFromRpyDeg(e.before.rpy_deg)),
                                    rotationFromRpyDeg(e.after.rpy_deg))).map((x) => x / e.dt);
  const l = twist.linear, a = twist.angular;
  check(near(l.x, v[0], 1e-9) && near(l.y, v[1], 1e-9) && near(l.z, v[2], 1e-9),
        `${what}: linear twist ${[l.x, l.y, l.z]} vs ${v}`);
  check(near(a.x, w[0], 1e-7) && near(a.y, w[1], 1e-7) && near(a.z, w[2], 1e-7),
        `${what}: angular twist ${[a.x, a.y, a.z]} vs ${w}`);
}

function checkMessage(msg, e, dataset, what) {
  switch (e.kind) {
    case 'png':
      checkHeader(msg, e, `${e.sensor}_optical_frame`, e.sensorNs, dataset, what);
      checkImage(msg, e, what);
      break;
    case 'ply':
      checkHeader(msg, e, `${e.sensor}_optical_frame`, e.sensorNs, dataset, what);
      checkCloud(msg, e, what);
      break;
    case 'camera_info':
      checkHeader(msg, e, `${e.sensor}_optical_frame`, e.sensorNs, dataset, what);
      checkCameraInfo(msg, e, what);
      break;
    case 'tf_static':
      checkTfStatic(msg, e, what);
      break;
    case 'tf': {
      check(msg.transforms.length === 1, `${what}: one transform`);
      const t = msg.transforms[0];
      check(t.header.frame_id === 'world' && t.child_frame_id === 'rig', `${what}: frames`);
      check(stampNs(t.header.stamp) === e.frameNs, `${what}: stamp`);
      checkRigPose(t.transform.translation, t.transform.rotation, e, what);
      break;
    }
    case 'odom':
      checkHeader(msg, e, 'world', e.frameNs, dataset, what);
      check(msg.child_frame_id === 'rig', `${what}: child frame`);
      checkRigPose(msg.pose.pose.position, msg.pose.pose.orientation, e, what);
      checkTwist(msg.twist.twist, e, what);
      break;
    case 'json':
      check(msg.data === fs.readFileSync(e.file, 'utf8'), `${what}: differs from ${e.file}`);
      break;
    default:
      check(false, `${what}: unknown expectation ${e.kind}`);
  }
}

// ---- The file ----

// The schema's definitions against @foxglove/rosmsg-msgs-common's ROS 2 Humble ones.
function checkSchema(schema, readers) {
  check(schema.encoding === 'ros2msg', `schema ${schema.name}: encoding ${schema.encoding}`);
  const text = new TextDecoder().decode(schema.data);
  const defs = readers.rosmsg.parse(text, { ros2: true });
  const type = schema.name.replace('/msg/', '/');
  check(defs[0].name === undefined || defs[0].name === type, `schema ${schema.name}: root name`);
  defs[0].name = type;
  const strip = (d) => d.definitions.map((f) => [f.name, f.type, !!f.isArray, f.arrayLength,
                                                 !!f.isComplex, !!f.isConstant, f.value]);
  for (const d of defs) {
    const reference = readers.common.ros2humble[d.name];
    check(reference, `schema ${schema.name}: ${d.name} is not a ROS 2 Humble message`);
    if (reference) {
      check(JSON.stringify(strip(d)) === JSON.stringify(strip(reference)),
            `schema ${schema.name}: ${d.name} differs from ROS 2 Humble`);
    }
  }
  return defs;
}

function readRecords(bytes, readers) {
  const reader = new readers.mcap.McapStreamReader({ validateCrcs: true });
  reader.append(bytes);
  const records = [];
  for (let r; (r = reader.nextRecord());) records.push(r);
  check(reader.done(), 'the stream reader did not reach the footer and closing magic');
  return records;
}

async function checkSummary(bytes, records, readers) {
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
  };
  const indexed = await readers.mcap.McapIndexedReader.Initialize({ readable });  // summary CRC
  const messages = records.filter((r) => r.type === 'Message');
  const stats = indexed.statistics;
  check(stats && stats.messageCount === BigInt(messages.length), 'statistics.messageCount');
  const times = messages.map((m) => m.logTime);
  const min = times.reduce((a, b) => (b < a ? b : a)), max = times.reduce((a, b) => (b > a ? b : a));
  check(stats.messageStartTime === min && stats.messageEndTime === max, 'statistics time range');
  check(stats.channelCount === indexed.channelsById.size && stats.schemaCount === indexed.schemasById.size,
        'statistics channel and schema counts');
  for (const [id, count] of stats.channelMessageCounts) {
    check(BigInt(messages.filter((m) => m.channelId === id).length) === count,
          `statistics count of channel ${id}`);
  }
  check(indexed.header.profile === 'ros2', `profile ${indexed.header.profile}`);
  // Through the chunk and message indexes, every message once, byte for byte, in log time order.
  check(indexed.chunkIndexes.length > 0 && stats.chunkCount === indexed.chunkIndexes.length,
        'chunk indexes');
  const byKey = new Map(messages.map((m) => [`${m.channelId}/${m.sequence}`, m]));
  let indexedCount = 0, lastTime = -1n;
  for await (const m of indexed.readMessages()) {
    const s = byKey.get(`${m.channelId}/${m.sequence}`);
    check(s && Buffer.from(s.data).equals(Buffer.from(m.data)) && s.logTime === m.logTime,
          `indexed read of channel ${m.channelId} message ${m.sequence}`);
    check(m.logTime >= lastTime, 'indexed read out of log time order');
    lastTime = m.logTime;
    ++indexedCount;
  }
  check(indexedCount === messages.length, `indexed read: ${indexedCount} of ${messages.length}`);
  // The data section's CRC, computed here with @foxglove/crc over the bytes before DataEnd.
  const crc = readers.crc.crc32(bytes.subarray(0, Number(indexed.dataEndOffset)));
  check(indexed.dataSectionCrc === crc, `data section CRC ${indexed.dataSectionCrc} != ${crc}`);
  return indexed;
}

async function main() {
  let args;
  try {
    args = parseArgs(process.argv.slice(2));
  } catch (e) {
    console.error(`check_mcap: ${e.message}`);
    process.exit(2);
  }
  const readers = loadReaders();
  const bytes = new Uint8Array(fs.readFileSync(args.mcap));
  const records = readRecords(bytes, readers);
  const indexed = await checkSummary(bytes, records, readers);

  const { dataset, frames, expected } = expectedMessages(args.folder, args.gtImages);
  const schemas = new Map(), channels = new Map();
  for (const r of records) {
    if (r.type === 'Schema' && !schemas.has(r.id)) {
      const defs = checkSchema(r, readers);
      schemas.set(r.id, { name: r.name, reader: new readers.serialization.MessageReader(defs),
                          writer: new readers.serialization.MessageWriter(defs) });
    }
    if (r.type === 'Channel') {
      check(r.messageEncoding === 'cdr', `${r.topic}: message encoding ${r.messageEncoding}`);
      channels.set(r.id, r);
    }
  }
  check(JSON.stringify([...channels.values()].map((c) => c.topic).sort()) ===
        JSON.stringify(Object.keys(expected).sort()),
        `topics ${[...channels.values()].map((c) => c.topic).sort()} vs ${Object.keys(expected).sort()}`);

  const seen = {};
  const lastLog = {}, lastStamp = {};
  for (const m of records.filter((r) => r.type === 'Message')) {
    const channel = channels.get(m.channelId);
    const topic = channel.topic;
    const schema = schemas.get(channel.schemaId);
    const i = (seen[topic] = (seen[topic] || 0) + 1) - 1;
    const what = `${topic}[${i}]`;
    const msg = schema.reader.readMessage(m.data);
    check(schema.reader.lastReadByteLength() === m.data.byteLength,
          `${what}: decoding used ${schema.reader.lastReadByteLength()} of ${m.data.byteLength} bytes`);
    check(Buffer.from(schema.writer.writeMessage(msg)).equals(Buffer.from(m.data)),
          `${what}: written back, the CDR bytes differ`);
    check(m.sequence === i, `${what}: sequence ${m.sequence}`);
    check(lastLog[topic] === undefined || m.logTime >= lastLog[topic], `${what}: log time goes back`);
    lastLog[topic] = m.logTime;
    const e = (expected[topic] || [])[i];
    check(e, `${what}: not expected from the folder`);
    if (!e) continue;
    check(m.logTime === (dataset ? BigInt(e.k) * 100000000n : (e.sensorNs ?? e.frameNs)),
          `${what}: log time ${m.logTime}`);
    const header = msg.header || (msg.transforms && msg.transforms[0] && msg.transforms[0].header);
    if (header && !dataset) {
      const ns = stampNs(header.stamp);
      check(lastStamp[topic] === undefined || ns > lastStamp[topic], `${what}: stamp not increasing`);
      lastStamp[topic] = ns;
    }
    checkMessage(msg, e, dataset, what);
  }
  for (const [topic, list] of Object.entries(expected)) {
    check((seen[topic] || 0) === list.length, `${topic}: ${seen[topic] || 0} messages, expected ${list.length}`);
  }

  const summary = {
    file: args.mcap, bytes: bytes.length, kind: dataset ? 'dataset' : 'run', frames: frames.length,
    messages: Number(indexed.statistics.messageCount), topics: seen, failures,
  };
  console.log(JSON.stringify(summary));
  process.exit(failures === 0 ? 0 : 1);
}

main().catch((e) => {
  console.error(`check_mcap: FAIL: ${e.stack || e}`);
  process.exit(1);
});
