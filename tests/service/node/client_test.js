// SPDX-License-Identifier: GPL-3.0-or-later
// An independent client of topomorph.v1.QueryService, written against the .proto files alone
// (@grpc/grpc-js + @grpc/proto-loader, health through grpc-health-check). Run by run.sh against
// two real `topomorph serve` processes: plaintext without a token, and TLS with a token.
//
//   node client_test.js PROTO_DIR PLAIN_ADDRESS TLS_ADDRESS CA_PEM TOKEN_FILE EXPECTED_JSON
//
// EXPECTED_JSON holds what the store says through the topomorph CLI (`store info`, `store nearest`)
// and the shape names, so the answers are checked against the store, not against themselves.
'use strict';

const assert = require('node:assert/strict');
const fs = require('node:fs');
const path = require('node:path');
const grpc = require('@grpc/grpc-js');
const protoLoader = require('@grpc/proto-loader');
const health = require('grpc-health-check');

const [protoDir, plainAddress, tlsAddress, caFile, tokenFile, expectedFile] = process.argv.slice(2);
const expected = JSON.parse(fs.readFileSync(expectedFile, 'utf8'));
const token = fs.readFileSync(tokenFile, 'utf8').trim();

const definition = protoLoader.loadSync(path.join(protoDir, 'topomorph/v1/query_service.proto'), {
  includeDirs: [protoDir],
  keepCase: true,
  longs: Number,
  enums: String,
  defaults: true,
  oneofs: true,
});
const v1 = grpc.loadPackageDefinition(definition).topomorph.v1;
const HealthClient = grpc.makeGenericClientConstructor(health.service, 'Health');

const plain = new v1.QueryService(plainAddress, grpc.credentials.createInsecure());
const tls = new v1.QueryService(tlsAddress, grpc.credentials.createSsl(fs.readFileSync(caFile)));

function deadline(seconds = 10) {
  return new Date(Date.now() + seconds * 1000);
}

/// Calls `method` and resolves to {error, response}.
function call(client, method, request, metadata = new grpc.Metadata(), options = { deadline: deadline() }) {
  return new Promise((resolve) => {
    client[method](request, metadata, options, (error, response) => resolve({ error, response }));
  });
}

function bearer(value) {
  const md = new grpc.Metadata();
  md.set('authorization', value);
  return md;
}

async function ok(client, method, request, metadata) {
  const { error, response } = await call(client, method, request, metadata);
  assert.equal(error, null, `${method}: ${error && error.details}`);
  return response;
}

async function fails(client, method, request, code, text, metadata) {
  const { error } = await call(client, method, request, metadata);
  assert.ok(error, `${method} should fail with ${code}`);
  assert.equal(error.code, code, `${method}: got ${error.code} ${error.details}`);
  if (text) assert.ok(error.details.includes(text), `${method}: '${error.details}' lacks '${text}'`);
}

const byName = (name) => ({ name });
const byId = (id) => ({ id });

const checks = [];
function check(name, body) {
  checks.push({ name, body });
}

check('health reports SERVING for the server and for the service', async () => {
  for (const service of ['', 'topomorph.v1.QueryService']) {
    const client = new HealthClient(plainAddress, grpc.credentials.createInsecure());
    const response = await new Promise((resolve, reject) =>
      client.check({ service }, { deadline: deadline() }, (e, r) => (e ? reject(e) : resolve(r))),
    );
    assert.equal(response.status, 'SERVING');
    client.close();
  }
  const unknown = new HealthClient(plainAddress, grpc.credentials.createInsecure());
  const error = await new Promise((resolve) =>
    unknown.check({ service: 'no.such.Service' }, { deadline: deadline() }, (e) => resolve(e)),
  );
  assert.equal(error.code, grpc.status.NOT_FOUND);
  unknown.close();
});

check('GetStoreStatus and ListRuns agree with `store info`', async () => {
  const s = await ok(plain, 'GetStoreStatus', {});
  assert.equal(s.run_kind, 'allpairs');
  assert.equal(s.shape_count, expected.info.shapes);
  assert.equal(s.pairs_total, expected.info.pairs_total);
  assert.equal(s.pairs_committed, expected.info.pairs_committed);
  assert.equal(s.pairs_failed, expected.info.pairs_failed);
  assert.equal(s.collection_fingerprint, expected.info.collection_fingerprint);
  assert.equal(s.method, expected.info.method);
  assert.equal(s.complete, true);
  assert.equal(s.still_writing, false);
  const runs = await ok(plain, 'ListRuns', {});
  assert.equal(runs.runs[0].kind, 'allpairs');
  assert.ok(runs.runs[0].served_by.includes('GetCorrespondence'));
});

check('ListShapes pages through the shapes by id', async () => {
  const all = await ok(plain, 'ListShapes', {});
  assert.deepEqual(
    all.shapes.map((s) => s.name),
    expected.names,
  );
  const page = await ok(plain, 'ListShapes', { offset: 1, limit: 1 });
  assert.equal(page.shapes.length, 1);
  assert.equal(page.shapes[0].id, 1);
  assert.equal(page.shape_count, expected.names.length);
});

check('GetShape returns the native graph JSON', async () => {
  const shape = await ok(plain, 'GetShape', { shape: byName(expected.names[0]) });
  const graph = JSON.parse(shape.graph_json);
  assert.equal(shape.summary.id, 0);
  assert.equal(shape.parts.length, shape.summary.part_count);
  assert.ok(Array.isArray(graph.parts));
  assert.equal(graph.parts.length, shape.summary.part_count);
  assert.ok(!shape.graph_json.includes(expected.store_dir), 'no server path in the answer');
});

check('GetDistance, GetDistanceRow and Nearest agree with `store nearest`', async () => {
  for (const row of expected.nearest) {
    const id = expected.names.indexOf(row.shape);
    const answer = await ok(plain, 'Nearest', { shape: byName(row.shape), k: expected.k, distance: 'DISTANCE_KIND_ENERGY' });
    assert.equal(answer.distance, 'DISTANCE_KIND_ENERGY');
    assert.deepEqual(
      answer.neighbours.map((n) => [n.shape.name, n.distance]),
      row.nearest.map((n) => [n.shape, n.distance]),
    );
    const distances = await ok(plain, 'GetDistanceRow', { shape: byId(id) });
    assert.equal(distances.distances.length, expected.names.length);
    assert.equal(distances.distances[id], 0);
    for (const n of row.nearest) {
      const d = await ok(plain, 'GetDistance', { a: byName(row.shape), b: byName(n.shape) });
      assert.equal(d.state, 'PAIR_STATE_COMPUTED');
      assert.equal(d.distance, n.distance);
      assert.equal(distances.distances[expected.names.indexOf(n.shape)], n.distance);
    }
  }
});

check('Nearest ranks by the covered distance unless asked otherwise, as `store nearest` does', async () => {
  for (const row of expected.nearest_covered) {
    const answer = await ok(plain, 'Nearest', { shape: byName(row.shape), k: expected.k });
    assert.equal(answer.distance, 'DISTANCE_KIND_COVERED');
    assert.equal(answer.uncovered_weight, 0.5);
    assert.deepEqual(
      answer.neighbours.map((n) => [n.shape.name, n.distance]),
      row.nearest.map((n) => [n.shape, n.distance]),
    );
  }
  await fails(plain, 'Nearest', { shape: byId(0), k: 1, uncovered_weight: -1 }, grpc.status.INVALID_ARGUMENT, 'uncovered_weight:');
});

check('GetCorrespondence is oriented as asked', async () => {
  const [a, b] = expected.names;
  const ab = await ok(plain, 'GetCorrespondence', { a: byName(a), b: byName(b) });
  const ba = await ok(plain, 'GetCorrespondence', { a: byName(b), b: byName(a) });
  assert.equal(ab.state, 'PAIR_STATE_COMPUTED');
  assert.equal(ab.source.name, a);
  assert.equal(ba.source.name, b);
  assert.equal(ab.energies.total, ba.energies.total);
  assert.equal(ab.energies.source_to_target, ba.energies.target_to_source);
  assert.notEqual(ab.direction, ba.direction);
  assert.equal(ab.matches.length, ba.matches.length);
  assert.ok(ab.matches.length > 0);
  for (let k = 0; k < ab.matches.length; ++k) {
    assert.deepEqual(
      ab.matches[k].source_parts.map((p) => p.id),
      ba.matches[k].target_parts.map((p) => p.id),
    );
    assert.ok(ab.matches[k].kind.startsWith('MATCH_KIND_'));
    assert.ok(ab.matches[k].origin.startsWith('MATCH_ORIGIN_'));
  }
  assert.deepEqual(
    ab.unmatched_source.map((p) => p.id),
    ba.unmatched_target.map((p) => p.id),
  );
});

check('unknown ids are NOT_FOUND and malformed requests INVALID_ARGUMENT naming the field', async () => {
  await fails(plain, 'GetShape', { shape: byName('no-such-shape') }, grpc.status.NOT_FOUND, "'no-such-shape'");
  await fails(plain, 'GetDistance', { a: byId(0), b: byId(100000) }, grpc.status.NOT_FOUND, 'b:');
  await fails(plain, 'GetDistance', { b: byId(0) }, grpc.status.INVALID_ARGUMENT, 'a: required');
  await fails(plain, 'Nearest', { shape: byId(0), k: 0 }, grpc.status.INVALID_ARGUMENT, 'k:');
  await fails(plain, 'GetCorrespondence', { a: byId(1), b: byId(1) }, grpc.status.INVALID_ARGUMENT, 'b:');
  await fails(plain, 'LiveInBetween', { a: byId(0), b: byId(1), t: -0.5 }, grpc.status.INVALID_ARGUMENT, 't:');
});

/// Reads a GetMesh stream: resolves to {chunks, error}.
function readMesh(client, request, metadata = new grpc.Metadata()) {
  return new Promise((resolve) => {
    const chunks = [];
    const stream = client.GetMesh(request, metadata, { deadline: deadline(120) });
    stream.on('data', (c) => chunks.push(c));
    stream.on('error', (error) => resolve({ chunks, error }));
    stream.on('end', () => resolve({ chunks, error: null }));
  });
}

check('analysis and stored-blend RPCs answer FAILED_PRECONDITION naming the command', async () => {
  const pair = { a: byId(0), b: byId(1) };
  for (const [method, request] of [
    ['GetMedoids', {}],
    ['GetClusters', {}],
    ['GetPartClasses', {}],
    ['GetEmbedding', {}],
    ['GetTransitiveCorrespondence', pair],
  ])
    await fails(plain, method, request, grpc.status.FAILED_PRECONDITION, 'topomorph analyze');
  // The TLS server's store has no blend runs.
  const auth = bearer(`Bearer ${token}`);
  for (const [method, request] of [
    ['ListBlendPaths', pair],
    ['GetInBetween', { ...pair, path: 0, index: 0 }],
  ])
    await fails(tls, method, request, grpc.status.FAILED_PRECONDITION, 'topomorph blends', auth);
  const { chunks, error } = await readMesh(tls, { stored: { ...pair, path: 0, index: 0 }, format: 'MESH_FORMAT_OBJ' }, auth);
  assert.equal(chunks.length, 0);
  assert.ok(error, 'GetMesh of a stored in-between without runs should fail');
  assert.equal(error.code, grpc.status.FAILED_PRECONDITION, String(error.details));
  assert.ok(error.details.includes('topomorph blends'));
});

check('LiveInBetween is what `blend-at` writes for the pair', async () => {
  const ib = await ok(plain, 'LiveInBetween', { a: byName('chair_000'), b: byName('chair_001'), t: 0.5 });
  assert.equal(ib.source.name, 'chair_000');
  assert.equal(ib.target.name, 'chair_001');
  assert.equal(ib.t, 0.5);
  assert.deepEqual(JSON.parse(ib.graph_json), expected.live_graph);
  assert.equal(ib.part_count, expected.live_graph.parts.length);
  assert.deepEqual(
    ib.deviations.map((d) => d.filter),
    ['global_symmetry', 'group_symmetry', 'contact'],
  );
  await fails(plain, 'LiveInBetween', { a: byId(0), b: byId(1), t: 1.5 }, grpc.status.INVALID_ARGUMENT, 't:');
  await fails(plain, 'LiveInBetween', { a: byId(0), b: byId(0), t: 0.5 }, grpc.status.INVALID_ARGUMENT, 'b:');
  await fails(plain, 'LiveInBetween', { b: byId(0), t: 0.5 }, grpc.status.INVALID_ARGUMENT, 'a:');
  await fails(plain, 'LiveInBetween', { a: byName('nope'), b: byId(0), t: 0.5 }, grpc.status.NOT_FOUND, 'nope');
});

check('ListBlendPaths and GetInBetween serve the stored blend run', async () => {
  const paths = await ok(plain, 'ListBlendPaths', { a: byName('chair_000'), b: byName('chair_001') });
  assert.equal(paths.paths.length, 2);
  assert.ok(paths.paths[0].score >= paths.paths[1].score, 'best first');
  const best = paths.paths[0];
  assert.ok(best.inbetween_count > 0);
  const ib = await ok(plain, 'GetInBetween', { a: byName('chair_000'), b: byName('chair_001'), path: best.index, index: 0 });
  const graph = JSON.parse(ib.graph_json);
  assert.equal(graph.parts.length, ib.part_count);
  assert.ok(ib.t >= 0 && ib.t <= 1);
  assert.equal(ib.plausible, true);
  await fails(plain, 'GetInBetween', { a: byName('chair_000'), b: byName('chair_001'), path: 99, index: 0 },
    grpc.status.NOT_FOUND, 'path:');
  await fails(plain, 'ListBlendPaths', { a: byName('chair_001'), b: byName('chair_000') }, grpc.status.NOT_FOUND, 'reverse');
  const runs = await ok(plain, 'ListRuns', {});
  assert.ok(runs.runs.some((r) => r.kind === 'blends' && r.served_by.includes('ListBlendPaths')));
});

check('GetMesh streams a whole OBJ in order, and names a missing format', async () => {
  const { chunks, error } = await readMesh(plain, {
    live: { a: byName('chair_000'), b: byName('chair_001'), t: 0 },
    format: 'MESH_FORMAT_OBJ',
  });
  assert.equal(error, null, String(error && error.details));
  assert.ok(chunks.length >= 1);
  let offset = 0;
  for (const c of chunks) {
    assert.equal(c.offset, offset);
    assert.equal(c.total_bytes, chunks[0].total_bytes);
    assert.equal(c.format, 'MESH_FORMAT_OBJ');
    offset += c.data.length;
  }
  assert.equal(offset, chunks[0].total_bytes);
  const text = Buffer.concat(chunks.map((c) => c.data)).toString('utf8');
  assert.ok(text.includes('\nv ') && text.includes('\nf '), 'an OBJ with vertices and faces');
  const bad = await readMesh(plain, { live: { a: byId(0), b: byId(1), t: 0.5 } });
  assert.equal(bad.error.code, grpc.status.INVALID_ARGUMENT);
  assert.ok(bad.error.details.includes('format:'));
});

check('deadlines are honoured', async () => {
  const { error } = await call(plain, 'GetStoreStatus', {}, new grpc.Metadata(), { deadline: new Date(Date.now() - 1000) });
  assert.equal(error.code, grpc.status.DEADLINE_EXCEEDED);
});

check('TLS with a token: the right token works, a missing or wrong one is UNAUTHENTICATED', async () => {
  await fails(tls, 'GetStoreStatus', {}, grpc.status.UNAUTHENTICATED);
  await fails(tls, 'GetStoreStatus', {}, grpc.status.UNAUTHENTICATED, null, bearer(`Bearer ${token}x`));
  await fails(tls, 'Nearest', { shape: byId(0), k: 1 }, grpc.status.UNAUTHENTICATED, null, bearer(token));
  const s = await ok(tls, 'GetStoreStatus', {}, bearer(`Bearer ${token}`));
  assert.equal(s.pairs_committed, expected.info.pairs_committed);
  const d = await ok(tls, 'GetDistance', { a: byId(0), b: byId(1) }, bearer(`Bearer ${token}`));
  assert.equal(d.state, 'PAIR_STATE_COMPUTED');
  // Without the CA the server's certificate is not trusted.
  const untrusted = new v1.QueryService(tlsAddress, grpc.credentials.createSsl());
  const { error } = await call(untrusted, 'GetStoreStatus', {}, bearer(`Bearer ${token}`), { deadline: deadline(3) });
  assert.equal(error.code, grpc.status.UNAVAILABLE);
  untrusted.close();
});

(async () => {
  let failed = 0;
  for (const { name, body } of checks) {
    try {
      await body();
      console.log(`ok   ${name}`);
    } catch (e) {
      ++failed;
      console.log(`FAIL ${name}\n     ${e.stack || e}`);
    }
  }
  plain.close();
  tls.close();
  console.log(`${checks.length - failed} of ${checks.length} checks passed`);
  process.exit(failed === 0 ? 0 : 1);
})();
