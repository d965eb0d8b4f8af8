#!/usr/bin/env python3
"""The size rules of perch's production code (issue 24 "Done when"): no production .cc/.h over
MAX_FILE_LINES lines and no function body over MAX_FUNCTION_LINES lines. Production is engine/,
controllers/, sweeps/, reports/, cli/ and python/ (python/perch_module.cc included); tests/ is not.

Functions are found by a plain scan, not a parser: with comments, string and character literals
blanked out, a '{' at namespace scope (or in a class body) that follows a ')' (with only qualifiers
such as const, override, noexcept, or a trailing return type or an initialiser list between) opens
a function body, and its matching '}' closes it. Namespaces, classes, structs, enums and
initialisers do not count. A lambda inside a body counts toward its function.

Usage: size_rules.py ROOT               check the tree at ROOT (exit 1 listing every violation)
       size_rules.py --list ROOT        print every function and file over the limits
       size_rules.py --self-test ROOT   also check that a planted long function is caught
"""
import os
import re
import shutil
import sys
import tempfile

from include_rules import run_rules  # the same command line (this folder is the script's)

MAX_FILE_LINES = 800
MAX_FUNCTION_LINES = 100
TOPS = ("engine", "controllers", "sweeps", "reports", "cli", "python")
SOURCE_ENDINGS = (".h", ".cc", ".cc.in")

SCOPE_OPENER = re.compile(r"\b(namespace|class|struct|union|enum)\b[^;{}()]*$")


def blank_comments_and_literals(text):
    """The text with comments, string and character literals replaced by spaces (newlines kept)."""
    def blank(match):
        return re.sub(r"[^\n]", " ", match.group(0))
    pattern = re.compile(r'//[^\n]*|/\*.*?\*/|R"(\w*)\(.*?\)\1"|"(\\.|[^"\\\n])*"|\'(\\.|[^\'\\\n])*\'', re.S)
    return pattern.sub(blank, text)


def functions(text):
    """(name, first line, body lines) of every function body at namespace or class scope."""
    code = blank_comments_and_literals(text)
    found = []
    stack = []  # for each open brace: "scope" (namespace/class) or "other"
    i = 0
    while i < len(code):
        c = code[i]
        if c == "{":
            if all(kind == "scope" for kind in stack):
                head = code[max(code.rfind(";", 0, i), code.rfind("}", 0, i), code.rfind("{", 0, i)) + 1:i]
                flat = " ".join(head.split())
                if SCOPE_OPENER.search(flat) or not flat or flat.endswith("=") or flat.startswith("#"):
                    stack.append("scope" if SCOPE_OPENER.search(flat) or not flat else "other")
                    i += 1
                    continue
                match = re.search(r"([~\w:]+|operator\s*\S+)\s*\(", flat)
                if ")" in flat and match:
                    end = matching_brace(code, i)
                    first = code.count("\n", 0, i) + 1
                    last = code.count("\n", 0, end) + 1
                    found.append((match.group(1), first, last - first - 1))
                    i = end + 1
                    continue
                stack.append("other")
            else:
                stack.append("other")
        elif c == "}":
            if stack:
                stack.pop()
        i += 1
    return found


def matching_brace(code, open_index):
    depth = 0
    for j in range(open_index, len(code)):
        if code[j] == "{":
            depth += 1
        elif code[j] == "}":
            depth -= 1
            if depth == 0:
                return j
    return len(code) - 1


def production_files(root):
    for top in TOPS:
        for dirpath, _, names in os.walk(os.path.join(root, top)):
            for name in sorted(names):
                if name.endswith(SOURCE_ENDINGS):
                    yield os.path.relpath(os.path.join(dirpath, name), root)


def measure(root):
    """(long files, long functions): [(path, lines)], [(path:function, first line, lines)]."""
    long_files, long_functions = [], []
    for path in sorted(production_files(root)):
        with open(os.path.join(root, path), encoding="utf-8") as f:
            text = f.read()
        lines = text.count("\n")
        if lines > MAX_FILE_LINES:
            long_files.append((path, lines))
        for name, first, body in functions(text):
            if body > MAX_FUNCTION_LINES:
                long_functions.append((f"{path}:{name}", first, body))
    return long_files, long_functions


def check(root):
    errors = []
    long_files, long_functions = measure(root)
    # No allow-list: the tree met both limits when the rule came in (issue 24), so none may exceed them.
    for path, lines in long_files:
        errors.append(f"{path}: {lines} lines, over {MAX_FILE_LINES}: split it by concept")
    for key, first, body in long_functions:
        errors.append(f"{key} (line {first}): a body of {body} lines, over {MAX_FUNCTION_LINES}: "
                      "make its steps functions of their own")
    return errors


def self_test(root):
    work = tempfile.mkdtemp(prefix="perch_size_rules.")
    try:
        for top in TOPS:
            shutil.copytree(os.path.join(root, top), os.path.join(work, top))
        planted = os.path.join(work, "engine", "planted.cc")
        body = "".join(f"  total += {n};  // {{ not a brace\n" for n in range(MAX_FUNCTION_LINES + 1))
        with open(planted, "w", encoding="utf-8") as f:
            f.write("namespace perch {\nint Planted(int total) const {\n" + body + "  return total;\n}\n}\n")
        errors = check(work)
        if not any(e.startswith("engine/planted.cc:Planted (line 2)") for e in errors):
            print("FAIL: a planted long function was not caught; got:", *errors, sep="\n  ")
            return False
        print("self-test: a planted long function is caught")
        return True
    finally:
        shutil.rmtree(work)


def main(argv):
    if len(argv) == 3 and argv[1] == "--list":
        long_files, long_functions = measure(argv[2])
        for path, lines in long_files:
            print(f"file {path}: {lines} lines")
        for key, first, body in long_functions:
            print(f"function {key} (line {first}): {body} lines")
        return 0
    return run_rules(argv, __doc__, check, self_test, "size",
                     f"sizes: every production file within {MAX_FILE_LINES} lines, every function within "
                     f"{MAX_FUNCTION_LINES}")


if __name__ == "__main__":
    sys.exit(main(sys.argv))
