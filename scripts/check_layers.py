#!/usr/bin/env python3
"""Checks the include graph against the layers of docs/ARCHITECTURE.md.

Every header under include/foothold/<layer>/ and every source and test under src/<layer>/ may
include only its own layer and the layers below it; a test may also include the test helpers in
testing/foothold_testing/. The program (apps/), the Python module, the benchmarks and the fuzz
targets sit above every layer. Prints each include that points up, with its file and line, and
exits 1 when there is any.

Usage: scripts/check_layers.py [--root DIR]   checks the tree at DIR (default: this repository)
       scripts/check_layers.py --self-test     checks the checker on a small tree with one upward
                                               include and one allowed one
"""
import os
import re
import sys
import tempfile

# Bottom to top; a folder holds one layer (learning/label is a layer of its own above learning:
# the label server needs a web server, the ranking does not; io/recording above io: only a
# reader of robot recordings needs the decompressors and SQLite).
LAYERS = ['base', 'io', 'io/recording', 'robot', 'terrain', 'perception', 'planning', 'output', 'learning',
          'learning/label', 'simulation', 'studies']
TOP = len(LAYERS)  # apps/, python/, bench/, fuzz/
INCLUDE = re.compile(r'^\s*#\s*include\s*"foothold/([a-z_/]+?)(?:\.h|/[A-Za-z0-9_]+\.h)"')


def layer_of_include(path):
    """The layer of an include's path ('foothold/<layer>/x.h' or the umbrella 'foothold/<layer>.h')."""
    best = None
    for name in LAYERS:
        if path == name or path.startswith(name + '/'):
            if best is None or len(name) > len(best):
                best = name
    return best


def layer_of_file(rel):
    """The rank of a file of the tree (None when the checker has no rule for it)."""
    parts = rel.split('/')
    if parts[0] in ('apps', 'python', 'bench', 'fuzz'):
        return TOP
    if parts[0] == 'src':
        inner = parts[1:]
    elif parts[:2] == ['include', 'foothold']:
        inner = parts[2:]
        umbrella = '/'.join(inner)[:-len('.h')]
        if umbrella in LAYERS:  # include/foothold/<layer>.h, the umbrella of a layer
            return LAYERS.index(umbrella)
    else:
        return None
    for depth in (2, 1):
        name = '/'.join(inner[:depth])
        if name in LAYERS and len(inner) > depth:
            return LAYERS.index(name)
    return None


def cpp_files(root):
    for top in ('src', 'include', 'apps', 'python', 'bench', 'fuzz'):
        for folder, _, names in os.walk(os.path.join(root, top)):
            for name in sorted(names):
                if name.endswith(('.h', '.cc')):
                    yield os.path.relpath(os.path.join(folder, name), root)


def check(root):
    """Lists the upward includes of the tree at `root` as strings."""
    found = []
    for rel in cpp_files(root):
        rank = layer_of_file(rel)
        if rank is None:
            continue
        with open(os.path.join(root, rel), encoding='utf-8') as f:
            for number, line in enumerate(f, 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                target = layer_of_include(m.group(1))
                if target is None:
                    found.append(f'{rel}:{number} includes "foothold/{m.group(1)}...", '
                                 'which is in no layer')
                elif LAYERS.index(target) > rank:
                    where = LAYERS[rank] if rank < TOP else 'the program'
                    found.append(f'{rel}:{number} ({where}) includes a header of {target}, '
                                 'a layer above it')
    return found


def self_test():
    files = {
        'src/base/ok.cc': '#include "foothold/base/error.h"\n',
        'src/perception/map.cc': '#include "foothold/io/png.h"\n#include "foothold/base.h"\n',
        'include/foothold/io/x.h': '\n#include "foothold/planning/cost_weights.h"\n',
        'src/learning/label/server.cc': '#include "foothold/learning/label_group.h"\n',
        'src/learning/y.cc': '#include "foothold/learning/label/label_api.h"\n',
        'apps/foothold/cmd.cc': '#include "foothold/simulation/world.h"\n',
        'include/foothold/learning/label.h': '#include "foothold/learning/label/label_api.h"\n',
    }
    with tempfile.TemporaryDirectory() as root:
        for rel, text in files.items():
            os.makedirs(os.path.dirname(os.path.join(root, rel)), exist_ok=True)
            with open(os.path.join(root, rel), 'w', encoding='utf-8') as f:
                f.write(text)
        found = sorted(check(root))
    expected = [
        'include/foothold/io/x.h:2 (io) includes a header of planning, a layer above it',
        'src/learning/y.cc:1 (learning) includes a header of learning/label, a layer above it',
    ]
    if found != expected:
        print('check_layers.py self-test failed: found', found, 'expected', expected)
        return 1
    print('check_layers.py self-test: the two upward includes found, nothing else')
    return 0


def main(argv):
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    args = argv[1:]
    if args == ['--self-test']:
        return self_test()
    if len(args) == 2 and args[0] == '--root':
        root = args[1]
    elif args:
        print(f'check_layers.py: unknown arguments {args} (see the comment at its top)')
        return 2
    found = check(root)
    for line in found:
        print(line)
    if found:
        print(f'check_layers.py: {len(found)} include(s) point up (docs/ARCHITECTURE.md, "Layers")')
        return 1
    print('check_layers.py: no include points up')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
