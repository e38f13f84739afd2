#!/usr/bin/env python3
"""An independent census of a ROS 1 bag (format 2.0), the oracle of the tests' exact counts.

Parses the bag with its own code (not foothold's): records, chunks (bz2 with Python's bz2 module,
lz4 with the `lz4` command-line tool, Debian package lz4), connections; prints per topic and type
the message count and, for sensor_msgs/PointCloud2, the points (width x height) and how many have a
non-finite x, y or z; then every TF edge (parent, child, message type) with its sample count and
time range.

Usage: scripts/ros1_bag_census.py BAG
"""
import bz2
import collections
import math
import struct
import subprocess
import sys


def fields(header):
    out, i = {}, 0
    while i < len(header):
        (n,) = struct.unpack_from('<I', header, i)
        name, value = header[i + 4:i + 4 + n].split(b'=', 1)
        out[name.decode()] = value
        i += 4 + n
    return out


def records(buf, pos, end):
    while pos < end:
        (hl,) = struct.unpack_from('<I', buf, pos)
        header = fields(buf[pos + 4:pos + 4 + hl])
        (dl,) = struct.unpack_from('<I', buf, pos + 4 + hl)
        start = pos + 8 + hl
        yield header, buf[start:start + dl]
        pos = start + dl


def string(d, o):
    (n,) = struct.unpack_from('<I', d, o)
    return d[o + 4:o + 4 + n].decode(), o + 4 + n


def cloud(d):
    frame, o = string(d, 12)  # seq, stamp
    height, width, nfields = struct.unpack_from('<III', d, o)
    o += 12
    layout = {}
    for _ in range(nfields):
        name, o = string(d, o)
        offset, datatype, _count = struct.unpack_from('<IBI', d, o)
        o += 9
        layout[name] = (offset, datatype)
    big, point_step, row_step, nbytes = struct.unpack_from('<BIII', d, o)
    data = d[o + 13:o + 13 + nbytes]
    order = '>' if big else '<'
    nonfinite = 0
    for r in range(height):
        for c in range(width):
            base = r * row_step + c * point_step
            xyz = [struct.unpack_from(order + {7: 'f', 8: 'd'}[layout[k][1]], data,
                                      base + layout[k][0])[0] for k in 'xyz']
            nonfinite += not all(math.isfinite(v) for v in xyz)
    return width * height, nonfinite


def transforms(d):
    (n,) = struct.unpack_from('<I', d, 0)
    o = 4
    for _ in range(n):
        sec, nsec = struct.unpack_from('<II', d, o + 4)
        parent, o = string(d, o + 12)
        child, o = string(d, o)
        o += 56
        yield parent, child, sec + nsec * 1e-9


def main(path):
    buf = open(path, 'rb').read()
    assert buf[:13] == b'#ROSBAG V2.0\n', 'not a ROS 1 bag v2.0'
    conns, counts = {}, collections.Counter()
    points, nonfinite = collections.Counter(), collections.Counter()
    edges, first, last = collections.Counter(), {}, {}
    chunks = 0

    def handle(h, d, in_chunk):
        nonlocal chunks
        op = h['op'][0]
        if op == 7:
            conns[struct.unpack('<I', h['conn'])[0]] = (h['topic'].decode(),
                                                        fields(d)['type'].decode())
        elif op == 2 and in_chunk:
            topic, typ = conns[struct.unpack('<I', h['conn'])[0]]
            counts[(topic, typ)] += 1
            if typ == 'sensor_msgs/PointCloud2':
                n, bad = cloud(d)
                points[topic] += n
                nonfinite[topic] += bad
            elif typ in ('tf2_msgs/TFMessage', 'tf/tfMessage'):
                for parent, child, t in transforms(d):
                    key = (parent, child, typ)
                    edges[key] += 1
                    first.setdefault(key, t)
                    last[key] = t
        elif op == 5:
            chunks += 1
            method = h['compression'].decode()
            if method == 'none':
                data = d
            elif method == 'bz2':
                data = bz2.decompress(d)
            else:
                data = subprocess.run(['lz4', '-d', '-c'], input=d, capture_output=True,
                                      check=True).stdout
            assert len(data) == struct.unpack('<I', h['size'])[0], 'chunk size'
            for h2, d2 in records(data, 0, len(data)):
                handle(h2, d2, True)

    for h, d in records(buf, 13, len(buf)):
        handle(h, d, False)
    print(f'{path}: {chunks} chunks, {len(conns)} connections')
    for (topic, typ), n in sorted(counts.items()):
        extra = (f'\t{points[topic]} points\t{nonfinite[topic]} non-finite'
                 if typ == 'sensor_msgs/PointCloud2' else '')
        print(f'{topic}\t{typ}\t{n} messages{extra}')
    for key, n in sorted(edges.items()):
        print('tf\t%s -> %s\t%s\t%d\t%.9f .. %.9f' % (key[0], key[1], key[2], n, first[key],
                                                     last[key]))


if __name__ == '__main__':
    main(sys.argv[1])
