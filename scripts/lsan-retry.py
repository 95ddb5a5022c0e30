#!/usr/bin/python3
"""Which failed tests of a sanitizer run failed only because LeakSanitizer's
own tracer crashed ("LeakSanitizer has encountered a fatal error": its
stop-the-world thread, not the program under test), as happens now and
then at the exit of a process with many threads.

Usage: scripts/lsan-retry.py BUILD_DIR
Prints the names of those tests, one a line, and exits 0 when every failed
test of BUILD_DIR/meson-logs/testlog.json is such a one (and there is at
least one); exits 1 when any failure is anything else: a leak report, an
AddressSanitizer or UndefinedBehaviorSanitizer error, a failed assertion, a
time-out.  scripts/test.sh then runs the printed tests once more."""
import json
import sys

TRACER = "LeakSanitizer has encountered a fatal error"
REAL = ("ERROR: LeakSanitizer: detected memory leaks", "ERROR: AddressSanitizer",
        "runtime error:", "[  FAILED  ]", "[  ERROR   ]")


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: scripts/lsan-retry.py BUILD_DIR")
    names, other = [], []
    with open(sys.argv[1] + "/meson-logs/testlog.json") as f:
        for line in f:
            t = json.loads(line)
            if t.get("result") in ("OK", "SKIP", "EXPECTEDFAIL"):
                continue
            text = (t.get("stdout") or "") + (t.get("stderr") or "")
            name = t["name"].split(" / ", 1)[-1]
            if TRACER in text and not any(r in text for r in REAL):
                names.append(name)
            else:
                other.append(name)
    if other or not names:
        print("lsan-retry.py: failures that are not LeakSanitizer's tracer: %s"
              % (" ".join(other) or "none found"), file=sys.stderr)
        return 1
    print("\n".join(names))
    return 0


if __name__ == "__main__":
    sys.exit(main())
