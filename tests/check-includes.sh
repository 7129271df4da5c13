#!/usr/bin/env bash
# The code calls only downward: no include cycle between modules of engine/ and runner/ (module
# X depends on Y when X.c or X.h includes Y.h), and runner/ and engine/tools/ use the engine only
# through engine/jetsim.h. Prints the longest chains of dependence; fails on a cycle or a
# reach into the engine's internals.
set -euo pipefail
cd "$(dirname "$0")/.."
exec python3 - <<'PY'
import glob, os, re, sys

inc = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
def local_includes(path):
    return inc.findall(open(path, encoding='utf-8').read())

status = 0
engine_headers = {os.path.basename(p) for p in glob.glob('engine/*.h')}
for path in sorted(glob.glob('runner/*.[ch]') + glob.glob('engine/tools/*.c')):
    for h in local_includes(path):
        if h in engine_headers and h != 'jetsim.h':
            print(f'check-includes: {path} includes engine/{h}; the engine is used through jetsim.h only',
                  file=sys.stderr)
            status = 1

for d in ('engine', 'runner'):
    modules = {os.path.splitext(os.path.basename(p))[0] for p in glob.glob(f'{d}/*.[ch]')}
    deps = {m: set() for m in modules}
    for m in modules:
        for ext in ('.c', '.h'):
            p = f'{d}/{m}{ext}'
            if os.path.exists(p):
                for h in local_includes(p):
                    t = os.path.splitext(os.path.basename(h))[0]
                    if t in modules and t != m:
                        deps[m].add(t)
    # depth-first search for a cycle
    state, stack, cycles = {}, [], []
    def visit(m):
        state[m] = 1
        stack.append(m)
        for t in sorted(deps[m]):
            if state.get(t) == 1:
                cyc = stack[stack.index(t):] + [t]
                print(f'check-includes: include cycle in {d}/: ' + ' -> '.join(cyc), file=sys.stderr)
                cycles.append(cyc)
            elif t not in state:
                visit(t)
        stack.pop()
        state[m] = 2
    for m in sorted(modules):
        if m not in state:
            visit(m)
    # the depth of each module (longest chain below it), to show the layering
    depth = {}
    def d_of(m, seen=()):
        if m in depth: return depth[m]
        if m in seen: return 0
        depth[m] = 1 + max((d_of(t, seen + (m,)) for t in deps[m]), default=0)
        return depth[m]
    top = sorted(modules, key=lambda m: (-d_of(m), m))[:3]
    if cycles: status = 1
    print(f'check-includes: {d}/: {len(modules)} modules, ' + (f'{len(cycles)} cycles' if cycles else 'no cycle') +
          '; deepest: ' + ', '.join(f'{m} ({d_of(m)} levels)' for m in top))
sys.exit(status)
PY
