#!/usr/bin/env python3
"""Measures the tree: lines of C++ per layer and the longest functions of the libraries.

Usage: scripts/code_stats.py [--root DIR] [--top N]
  DIR   the tree to measure (default: this repository); an older tree with the flat folders of
        src/ is measured by its folders
  N     how many of the longest functions to list (default 20)

A function is a definition at namespace scope of a source under src/ (the code is
clang-formatted: its signature starts in column 0 and its body ends with a '}' alone on a line);
its length counts the signature and the body. Tests (src/*/test/) are left out of the ranking.
"""
import os
import re
import sys

HEAD = re.compile(r'^(?!namespace\b|struct\b|class\b|enum\b|union\b|extern\b|using\b|#|//|\}|'
                  r'template\s*<[^>]*>\s*$)[A-Za-z_~].*')
NAME = re.compile(r'([A-Za-z_][A-Za-z0-9_:<>~]*(?:operator\S*)?)\s*\(')


def folder_of(rel):
    parts = rel.split('/')
    if parts[0] == 'src' or parts[:2] == ['include', 'foothold']:
        inner = parts[1:] if parts[0] == 'src' else parts[2:]
        if len(inner) == 1:  # an umbrella header include/foothold/<layer>.h
            return inner[0][:-len('.h')] if inner[0].endswith('.h') else inner[0]
        if len(inner) > 2 and inner[1] not in ('test',) and os.path.splitext(inner[1])[1] == '':
            return inner[0] + '/' + inner[1]
        return inner[0]
    return parts[0]


def functions(path):
    """(first line, length, name) of every function defined at namespace scope in `path`."""
    with open(path, encoding='utf-8') as f:
        lines = f.read().split('\n')
    found = []
    i = 0
    while i < len(lines):
        if not HEAD.match(lines[i]):
            i += 1
            continue
        start = i
        statement = lines[i]
        while not statement.rstrip().endswith(('{', ';', '}')) and i + 1 < len(lines):
            i += 1
            statement += ' ' + lines[i].strip()
        if statement.rstrip().endswith('{') and '(' in statement and \
                '=' not in statement.split('(')[0]:
            end = i + 1
            while end < len(lines) and lines[end] != '}':
                end += 1
            m = NAME.search(statement)
            found.append((start + 1, end - start + 1, m.group(1) if m else '?'))
            i = end
        i += 1
    return found


def main(argv):
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    top = 20
    args = argv[1:]
    while args:
        if args[0] == '--root' and len(args) > 1:
            root, args = args[1], args[2:]
        elif args[0] == '--top' and len(args) > 1:
            top, args = int(args[1]), args[2:]
        else:
            print(f'code_stats.py: unknown arguments {args} (see the comment at its top)')
            return 2
    lines = {}
    longest = []
    for top_folder in ('src', 'include', 'apps', 'python', 'bench', 'fuzz'):
        for folder, _, names in os.walk(os.path.join(root, top_folder)):
            for name in names:
                if not name.endswith(('.h', '.cc')):
                    continue
                path = os.path.join(folder, name)
                rel = os.path.relpath(path, root)
                with open(path, encoding='utf-8') as f:
                    count = sum(1 for _ in f)
                key = folder_of(rel)
                lines[key] = lines.get(key, 0) + count
                if rel.startswith('src/') and '/test/' not in rel and name.endswith('.cc'):
                    longest += [(n, rel, line, fn) for line, n, fn in functions(path)]
    print('lines of C++ (headers, sources and tests) per folder:')
    for key in sorted(lines):
        print(f'  {key:20s} {lines[key]:6d}')
    print(f'  {"total":20s} {sum(lines.values()):6d}')
    print(f'the {top} longest library functions (lines, file:line, name):')
    for n, rel, line, fn in sorted(longest, reverse=True)[:top]:
        print(f'  {n:4d}  {rel}:{line}  {fn}')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
