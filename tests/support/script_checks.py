"""What perch's Python script tests share: every check runs, a failure is collected and printed at
once, and the test's exit code comes at the end (1 with the count of failures, else 0 after the
passing line). A script adds tests/support to sys.path and imports from here."""
import sys

failures = []


def fail(message):
    failures.append(message)
    print("FAIL: " + message, file=sys.stderr)


def finish(passed_line):
    if failures:
        print(f"{len(failures)} check(s) failed", file=sys.stderr)
        return 1
    print(passed_line)
    return 0
