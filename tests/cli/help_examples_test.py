#!/usr/bin/python3
"""Every subcommand's --help ends with one example (issue 17, "One CLI convention"), and the example
is a command that subcommand takes: it starts `perch SUB`, each --option in it is one of the
subcommand's own options, and each shipped file it names exists.

Usage: help_examples_test.py PERCH SOURCE_DIR
"""
import os
import re
import subprocess
import sys


def run(perch, *args):
    done = subprocess.run([perch, *args], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, f"perch {' '.join(args)} exited {done.returncode}: {done.stderr}"
    return done.stdout


def subcommands(perch):
    text = run(perch, "--help")
    block = text[text.index("Subcommands:"):]
    names = re.findall(r"^  ([a-z][a-z-]*) ", block, re.M)
    assert len(names) >= 11, f"expected at least the 11 subcommands of issue 17, found {names}"
    return names


def main():
    perch, source = sys.argv[1], sys.argv[2]
    failures = []
    for sub in subcommands(perch):
        text = run(perch, sub, "--help")
        match = re.search(r"^Example:\n  (perch .*)$", text, re.M)
        if not match:
            failures.append(f"perch {sub} --help shows no 'Example:' line")
            continue
        example = match.group(1)
        if not example.startswith(f"perch {sub} "):
            failures.append(f"perch {sub}: the example runs another command: {example}")
        options = set(re.findall(r"(--[a-z][a-z-]*)", text[:match.start()]))
        command = example.split("   (")[0]  # a trailing "(...)" is a remark, not part of the command
        for option in re.findall(r"(?<!\S)(--[a-z][a-z-]*)", command):
            if option not in options:
                failures.append(f"perch {sub}: the example's {option} is not one of its options")
        for path in re.findall(r"(?<!\S)((?:configs|docs)/\S+)", command):
            if not os.path.exists(os.path.join(source, path)):
                failures.append(f"perch {sub}: the example names {path}, which is not in the source tree")
        print(f"ok  perch {sub}: {example}")
    for f in failures:
        print("FAIL", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
