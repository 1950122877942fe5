#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
# A Python client of `topomorph serve` with Debian's python3-grpcio only (no generated code): the
# standard health check (grpc.health.v1.Health/Check) and a server reflection listing
# (grpc.reflection.v1alpha, what gRPC 1.51 serves), whose descriptors must declare every RPC.
#   health_reflection.py ADDRESS
import sys

import grpc
from google.protobuf import descriptor_pb2

EXPECTED_RPCS = {
    "GetStoreStatus", "ListRuns", "ListShapes", "GetShape", "GetDistance", "GetDistanceRow", "Nearest",
    "GetCorrespondence", "GetMedoids", "GetClusters", "GetPartClasses", "GetEmbedding",
    "GetTransitiveCorrespondence", "ListBlendPaths", "GetInBetween", "LiveInBetween", "GetMesh",
}


def varint(value):
    out = bytearray()
    while True:
        byte = value & 0x7F
        value >>= 7
        if value:
            out.append(byte | 0x80)
        else:
            out.append(byte)
            return bytes(out)


def field(number, payload):
    """A length-delimited field (wire type 2)."""
    return varint(number << 3 | 2) + varint(len(payload)) + payload


def fields(data):
    """(number, wire type, value) of every top-level field of a message."""
    k = 0
    while k < len(data):
        key, k = read_varint(data, k)
        number, wire = key >> 3, key & 7
        if wire == 0:
            value, k = read_varint(data, k)
        elif wire == 2:
            length, k = read_varint(data, k)
            value, k = data[k:k + length], k + length
        else:
            raise ValueError(f"unexpected wire type {wire}")
        yield number, wire, value


def read_varint(data, k):
    shift = value = 0
    while True:
        byte = data[k]
        k += 1
        value |= (byte & 0x7F) << shift
        shift += 7
        if not byte & 0x80:
            return value, k


def health(channel, service):
    check = channel.unary_unary("/grpc.health.v1.Health/Check")
    request = field(1, service.encode()) if service else b""
    response = check(request, timeout=10)
    status = dict((n, v) for n, _, v in fields(response)).get(1, 0)
    return {0: "UNKNOWN", 1: "SERVING", 2: "NOT_SERVING", 3: "SERVICE_UNKNOWN"}[status]


def reflect(channel, requests):
    info = channel.stream_stream("/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo")
    return list(info(iter(requests), timeout=10))


def main():
    address = sys.argv[1]
    failures = []
    with grpc.insecure_channel(address) as channel:
        for service in ("", "topomorph.v1.QueryService"):
            status = health(channel, service)
            print(f"health {service or '(server)'}: {status}")
            if status != "SERVING":
                failures.append(f"health of '{service}' is {status}")

        # list_services = 7 → list_services_response = 6 { service = 1 { name = 1 } }
        (listing,) = reflect(channel, [field(7, b"")])
        services = []
        for n, _, v in fields(listing):
            if n == 6:
                for m, _, s in fields(v):
                    if m == 1:
                        services += [x.decode() for k, _, x in fields(s) if k == 1]
        print("services:", ", ".join(sorted(services)))
        for wanted in ("topomorph.v1.QueryService", "grpc.health.v1.Health"):
            if wanted not in services:
                failures.append(f"reflection does not list {wanted}")

        # file_containing_symbol = 4 → file_descriptor_response = 4 { file_descriptor_proto = 1 }
        (answer,) = reflect(channel, [field(4, b"topomorph.v1.QueryService")])
        methods = set()
        files = []
        for n, _, v in fields(answer):
            if n == 4:
                for m, _, raw in fields(v):
                    if m == 1:
                        fd = descriptor_pb2.FileDescriptorProto.FromString(raw)
                        files.append(fd.name)
                        for svc in fd.service:
                            if fd.package == "topomorph.v1" and svc.name == "QueryService":
                                methods |= {method.name for method in svc.method}
        print("descriptor files:", ", ".join(sorted(files)))
        print("QueryService methods:", len(methods))
        if methods != EXPECTED_RPCS:
            failures.append(f"methods differ: missing {sorted(EXPECTED_RPCS - methods)}, extra {sorted(methods - EXPECTED_RPCS)}")

    for f in failures:
        print("FAIL", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
