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
    const answer = await ok(plain, 'Nearest', { shape: byName(row.shape), k: expected.k });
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

check('analysis and blend RPCs answer FAILED_PRECONDITION naming the command', async () => {
  const pair = { a: byId(0), b: byId(1) };
  for (const [method, request] of [
    ['GetMedoids', {}],
    ['GetClusters', {}],
    ['GetPartClasses', {}],
    ['GetEmbedding', {}],
    ['GetTransitiveCorrespondence', pair],
  ])
    await fails(plain, method, request, grpc.status.FAILED_PRECONDITION, 'topomorph analyze');
  for (const [method, request] of [
    ['ListBlendPaths', pair],
    ['GetInBetween', { ...pair, path: 0, index: 0 }],
    ['LiveInBetween', { ...pair, t: 0.5 }],
  ])
    await fails(plain, method, request, grpc.status.FAILED_PRECONDITION, 'topomorph blend');
  const stream = plain.GetMesh({ live: { ...pair, t: 0.5 }, format: 'MESH_FORMAT_OBJ' }, new grpc.Metadata(), {
    deadline: deadline(),
  });
  const error = await new Promise((resolve) => {
    stream.on('data', () => resolve(new Error('GetMesh sent data')));
    stream.on('error', resolve);
    stream.on('end', () => resolve(new Error('GetMesh ended without a status')));
  });
  assert.equal(error.code, grpc.status.FAILED_PRECONDITION, String(error.details || error.message));
  assert.ok(error.details.includes('topomorph blend'));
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
