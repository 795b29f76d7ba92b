#!/usr/bin/env python3
"""One pass/fail summary over every JUnit XML file catkin, rostest and pytest wrote.

Usage: summarize_results.py TEST_RESULTS_DIR
Prints each failed or errored test case, then `Summary: N passed, N failed, N skipped`; exits 1
when anything failed, errored, or no test ran at all.
"""
import os
import sys
import xml.etree.ElementTree as ET


def summarize(root_dir):
    passed, failed, skipped, failures = 0, 0, 0, []
    for folder, _, files in sorted(os.walk(root_dir)):
        for name in sorted(files):
            if not name.endswith('.xml'):
                continue
            path = os.path.join(folder, name)
            try:
                tree = ET.parse(path)
            except ET.ParseError as err:
                failed += 1
                failures.append(f'{path}: unreadable result file ({err})')
                continue
            cases = tree.getroot().iter('testcase')
            for case in cases:
                label = f"{case.get('classname', '')}.{case.get('name', '')} ({name})"
                if case.find('failure') is not None or case.find('error') is not None:
                    failed += 1
                    node = case.find('failure') if case.find('failure') is not None else case.find('error')
                    failures.append(f"{label}: {(node.get('message') or node.text or '').strip()[:300]}")
                elif case.find('skipped') is not None:
                    skipped += 1
                else:
                    passed += 1
    return passed, failed, skipped, failures


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    passed, failed, skipped, failures = summarize(sys.argv[1])
    for line in failures:
        print('FAILED:', line)
    print(f'Summary: {passed} passed, {failed} failed, {skipped} skipped')
    if passed + failed == 0:
        print('No test ran.')
        return 1
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
