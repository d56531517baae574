#!/usr/bin/env python3
"""Counts test cases in JUnit XML files and prints "N passed, N failed".

A result file that cannot be parsed, a test executable that produced no
file (rostest writes a failure case then) and an empty result set all
count as failures: a run that tested nothing must not look green.
rostest writes two files per .test: rosunit-*.xml with the test node's own
cases and rostest-*.xml with one wrapper case for the whole launch; a
passing wrapper is not counted again, a failing one is.
"""
import pathlib
import sys
import xml.etree.ElementTree as ET


def reason(case, max_lines=25):
    """The failure's message and the last lines of its text, for a CI log
    that holds only this script's output."""
    parts = []
    for tag in ("failure", "error", "skipped"):
        for node in case.findall(tag):
            if node.get("message"):
                parts.append(node.get("message").strip())
            if node.text and node.text.strip():
                parts.extend(node.text.strip().splitlines()[-max_lines:])
    lines = [line for part in parts for line in part.splitlines()]
    return "\n".join("   " + line for line in lines[-max_lines:])


def main(argv):
    """argv: result folders, then optionally --also PASSED FAILED (counts of
    checks that write no XML, such as fuzz runs)."""
    args = argv[1:]
    passed = failed = 0
    if "--also" in args:
        i = args.index("--also")
        passed, failed = int(args[i + 1]), int(args[i + 2])
        args = args[:i] + args[i + 3:]
    roots = [pathlib.Path(a) for a in args] or [pathlib.Path(".")]
    failures = []
    reasons = []  # (case, why), printed before the summary
    files = sorted(f for root in roots for f in root.rglob("*.xml"))
    for path in files:
        try:
            tree = ET.parse(path)
        except ET.ParseError as err:
            failed += 1
            failures.append(f"{path}: unreadable ({err})")
            continue
        for case in tree.getroot().iter("testcase"):
            name = f"{case.get('classname', '')}.{case.get('name', '')}"
            bad = case.find("failure") is not None or case.find("error") is not None
            skipped = case.find("skipped") is not None or case.get("status") == "notrun"
            if bad or skipped:
                failed += 1
                failures.append(f"{path.name}: {name}" + (" (skipped)" if skipped else ""))
                reasons.append((f"{path.name}: {name}", reason(case)))
            elif not path.name.startswith("rostest-"):
                passed += 1
    if passed + failed == 0:
        failed = 1
        failures.append("no test results under " + ", ".join(map(str, roots)))
    for name, why in reasons:
        if why:
            print(f"-- why {name} failed:")
            print(why)
    for line in failures:
        print("FAILED:", line)
    print(f"{passed} passed, {failed} failed")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
