"""make check-sizes: no function in engine/ or runner/ longer than 80 lines, no file longer than 600.

A function's length is from the first line of its definition to its closing brace. The count
skips strings, characters and comments when it follows the braces, which is enough for this
code's style (clang-format: a function's closing brace alone at column 0)."""
import glob
import re
import sys

MAX_FUNCTION, MAX_FILE = 80, 600


def code_only(text):
    """The text with comments, strings and character literals blanked (newlines kept)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith('/*', i):
            j = text.find('*/', i + 2)
            j = n if j < 0 else j + 2
            out.append(''.join(ch if ch == '\n' else ' ' for ch in text[i:j]))
            i = j
        elif text.startswith('//', i):
            j = text.find('\n', i)
            j = n if j < 0 else j
            out.append(' ' * (j - i))
            i = j
        elif c in '"\'':
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == '\\' else 1
            out.append(c + ''.join(ch if ch == '\n' else ' ' for ch in text[i + 1:j]) + c)
            i = j + 1
        else:
            out.append(c)
            i += 1
    return ''.join(out)


def functions(path):
    """(name, first line, length) of each function defined in path."""
    lines = code_only(open(path, encoding='utf-8').read()).split('\n')
    depth, start, found = 0, None, []
    for k, line in enumerate(lines):
        if depth == 0 and start is None and re.match(r'[A-Za-z_]', line) and '(' in line:
            start = k
        if depth == 0 and start is not None and line.rstrip().endswith(';') and '{' not in line:
            start = None  # a declaration
        opened = line.count('{')
        if depth == 0 and opened and start is not None and re.search(r'\)\s*\{', ' '.join(lines[start:k + 1])):
            name = re.search(r'([A-Za-z_][A-Za-z_0-9]*)\s*\(', ' '.join(lines[start:k + 1])).group(1)
            body_start = start
        elif depth == 0 and opened:
            body_start = None
        depth += opened - line.count('}')
        if depth == 0 and '}' in line:
            if start is not None and body_start is not None:
                found.append((name, body_start + 1, k - body_start + 1))
            start = body_start = None
    return found


status = 0
for path in sorted(glob.glob('engine/*.c') + glob.glob('engine/*.h') + glob.glob('runner/*.c') +
                   glob.glob('runner/*.h')):
    n_lines = open(path, encoding='utf-8').read().count('\n')
    if n_lines > MAX_FILE:
        print(f'check-sizes: {path} has {n_lines} lines, more than {MAX_FILE}', file=sys.stderr)
        status = 1
    if path.endswith('.c'):
        for name, line, length in functions(path):
            if length > MAX_FUNCTION:
                print(f'check-sizes: {path}:{line}: {name} has {length} lines, more than {MAX_FUNCTION}',
                      file=sys.stderr)
                status = 1
if status == 0:
    print(f'check-sizes: ok (functions at most {MAX_FUNCTION} lines, files at most {MAX_FILE})')
sys.exit(status)
