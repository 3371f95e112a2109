#!/usr/bin/env python3
"""Counts the JUnit results catkin wrote and prints `N passed, N failed, N skipped`.

Exit status 1 when anything failed or when no test ran at all."""
import pathlib
import sys
import xml.etree.ElementTree as ET


def main(root: str) -> int:
    passed = failed = skipped = 0
    failures = []
    files = sorted(pathlib.Path(root).rglob("*.xml"))
    for path in files:
        try:
            tree = ET.parse(path)
        except ET.ParseError as err:
            failed += 1
            failures.append(f"{path}: unreadable result file ({err})")
            continue
        for case in tree.iter("testcase"):
            name = f"{case.get('classname', '')}.{case.get('name', '')}"
            bad = case.find("failure")
            if bad is None:
                bad = case.find("error")
            if bad is not None:
                failed += 1
                detail = (bad.get("message") or bad.text or "").strip().splitlines()[:4]
                failures.append(name + "".join("\n    " + line for line in detail))
            elif case.find("skipped") is not None or case.get("status") == "notrun":
                skipped += 1
            else:
                passed += 1
    for name in failures:
        print(f"FAILED: {name}", file=sys.stderr)
    if not files:
        print("no test results found", file=sys.stderr)
        failed += 1
    print(f"{passed} passed, {failed} failed, {skipped} skipped")
    return 1 if failed or passed == 0 else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "test_results"))
