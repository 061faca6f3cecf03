#!/usr/bin/python3
"""The structure rules a reviewer would otherwise check by hand (docs/code_map.md):

  modules    every folder of lib/ is a row of the module table of docs/code_map.md, and every
             row is a folder;
  functions  no function body in lib/ is longer than 120 lines;
  config     lib/config includes, directly or through other headers of lib/, parameter
             headers only: no engine, solver, mesh or file header.

Usage: check_layout.py ROOT [modules|functions|config ...]; exit 1 naming every violation."""
import os
import re
import sys

MAX_FUNCTION_LINES = 120
# Headers of lib/ that lib/config may reach: plain data (parameters, settings, values).
CONFIG_ALLOWED = re.compile(
    r"^(config/.*|core/.*|particles/.*|geometry/measures\.hpp|"
    r"dem/(dem_params|walls|contact_law)\.hpp|packing/pack_params\.hpp|linalg/solver_params\.hpp|"
    r"pfv/(flow_params|permeameter_params)\.hpp|io/output_params\.hpp|"
    r"sim/(run_settings|coupling_params)\.hpp)$")


def strip_code(text):
    """Comments, string and character literals blanked (newlines kept)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("\n" * text.count("\n", i, j))
            i = j
        elif text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            k = text.find("(", i)
            delim = ")" + text[i + 2:k] + '"'
            j = text.find(delim, k)
            j = n if j < 0 else j + len(delim)
            out.append('""' + "\n" * text.count("\n", i, j))
            i = j
        elif c in "\"'":
            # a digit separator (1'000'000) is not a character literal
            if c == "'" and i > 0 and text[i - 1].isalnum() and i + 1 < n and text[i + 1].isalnum():
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(c + c)
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


SCOPE = re.compile(r"\b(namespace|class|struct|union|enum)\b[^;{}()]*$|extern\s*\"\"\s*$")
FUNCTION_TAIL = re.compile(
    r"\)\s*(const\s*)?(noexcept(\([^)]*\))?\s*)?(override\s*)?(final\s*)?(->\s*[\w:<>,\s&*]+)?$")


def long_functions(path):
    text = strip_code(open(path, encoding="utf-8").read())
    found, stack, line = [], [], 1
    last = 0  # start of the text since the last brace or semicolon at this level
    for i, c in enumerate(text):
        if c == "\n":
            line += 1
        elif c == "{":
            before = text[last:i]
            flat = " ".join(before.split())
            if SCOPE.search(flat):
                kind = "scope"
            elif all(k[0] == "scope" for k in stack) and (FUNCTION_TAIL.search(flat) or re.search(r"\)\s*:\s*\w", flat)):
                kind = "function"
            else:
                kind = "block"
            stack.append((kind, line, flat[-60:]))
            last = i + 1
        elif c == "}":
            if stack:
                kind, start, name = stack.pop()
                if kind == "function" and line - start + 1 > MAX_FUNCTION_LINES:
                    found.append(f"{path}:{start}: {line - start + 1} lines ({name.strip()})")
            last = i + 1
        elif c == ";":
            last = i + 1
    return found


def check_functions(root):
    problems = []
    for base, _, files in os.walk(os.path.join(root, "lib")):
        for f in sorted(files):
            if f.endswith((".cpp", ".hpp")):
                problems += long_functions(os.path.join(base, f))
    return [f"function over {MAX_FUNCTION_LINES} lines: {p}" for p in problems]


def check_modules(root):
    lib = os.path.join(root, "lib")
    folders = {d for d in os.listdir(lib) if os.path.isdir(os.path.join(lib, d))}
    text = open(os.path.join(root, "docs", "code_map.md"), encoding="utf-8").read()
    rows = set(re.findall(r"^\| `(\w+)` \|", text, re.M))
    return ([f"lib/{m} is not in the module table of docs/code_map.md" for m in sorted(folders - rows)] +
            [f"docs/code_map.md lists module '{m}', which is not a folder of lib/" for m in sorted(rows - folders)])


INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def check_config(root):
    lib = os.path.join(root, "lib")
    problems, seen = [], {}
    todo = []
    for base, _, files in os.walk(os.path.join(lib, "config")):
        for f in files:
            if f.endswith((".cpp", ".hpp")):
                todo.append((os.path.relpath(os.path.join(base, f), lib), None))
    while todo:
        header, via = todo.pop()
        if header in seen:
            continue
        seen[header] = via
        path = os.path.join(lib, header)
        if not os.path.exists(path):
            continue  # a header outside lib/
        if header.endswith(".hpp") and not CONFIG_ALLOWED.match(header):
            chain = [header]
            while seen.get(chain[-1]):
                chain.append(seen[chain[-1]])
            problems.append("lib/config reaches " + " <- ".join(chain))
            continue
        for inc in INCLUDE.findall(open(path, encoding="utf-8").read()):
            todo.append((inc, header))
    return problems


def self_test():
    """The function check on a made-up file: it must find exactly the long functions."""
    import tempfile
    body = "  x += 1;\n" * 125
    src = (
        "namespace a {\nstruct S {\n  int f() const {\n" + body + "    return 0;\n  }\n};\n"  # in a class
        "int g(int x,\n      int y) {\n  const char c = '{';\n  auto l = [&] { return \"}\"; };\n"
        + body + "  return x;\n}\n"  # multi-line signature, brace literals, a lambda
        "S::S(int v)\n    : v_(v) {\n" + body + "}\n"  # member initialisers
        "int short_one() { return 1; }\n"
        "const int table[] = {\n" + "  1,\n" * 130 + "};\n"  # an initialiser is not a function
        "}  // namespace a\n")
    with tempfile.NamedTemporaryFile("w", suffix=".cpp", delete=False) as f:
        f.write(src)
    found = long_functions(f.name)
    os.unlink(f.name)
    starts = sorted(int(p.split(":")[1]) for p in found)
    # a function is reported at the line of its opening brace
    expected = [1 + src[:src.index("{", src.index(name))].count("\n") for name in ("int f()", "int g(", "S::S(")]
    ok = starts == sorted(expected)
    print(f"self-test: found {starts}, expected {sorted(expected)}: {'ok' if ok else 'FAILED'}")
    return 0 if ok else 1


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    root = argv[1]
    checks = argv[2:] or ["modules", "functions", "config"]
    table = {"modules": check_modules, "functions": check_functions, "config": check_config}
    problems = []
    for name in checks:
        problems += table[name](root)
    for p in problems:
        print(p)
    print(f"{', '.join(checks)}: {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
