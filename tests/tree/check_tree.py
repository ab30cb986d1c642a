#!/usr/bin/python3
"""The caps the tree keeps (issue #14), one check per run; ctest runs each (tests/tree/CMakeLists.txt).

  app-lines       app/ (*.cc, *.h, CMakeLists.txt) totals at most 900 lines
  file-lines      no library source file (*.cc, *.h under core/ generator/ renderer/ detector/
                  estimator/ eval/) over 600 lines
  ctest-names     `ctest -N` on the build folder lists only printable ASCII, no 0x addresses
  clang-format    `clang-format --dry-run -Werror` passes over every *.cc and *.h in git

Each failure names the file (or test) and the cap it breaks; exit 1 on any, 77 (ctest's skip)
when clang-format is missing.
"""

import argparse
import os
import re
import shutil
import subprocess
import sys

APP_MAX_LINES = 900
LIBRARY_MAX_LINES = 600
LIBRARY_DIRS = ("core", "generator", "renderer", "detector", "estimator", "eval")
SKIP = 77


def tree_files(source):
    """Tracked and untracked-but-not-ignored files (relative paths), or a walk without git."""
    try:
        out = subprocess.run(["git", "-C", source, "ls-files", "--cached", "--others", "--exclude-standard", "-z"],
                             check=True, capture_output=True).stdout
        files = [f for f in out.decode().split("\0") if f]
        return sorted(f for f in set(files) if os.path.isfile(os.path.join(source, f)))
    except (OSError, subprocess.CalledProcessError):
        files = []
        for root, dirs, names in os.walk(source):
            dirs[:] = [d for d in dirs if not d.startswith(".") and not d.startswith("build")]
            files += [os.path.relpath(os.path.join(root, n), source) for n in names]
        return sorted(files)


def line_count(path):
    with open(path, "rb") as f:
        data = f.read()
    return data.count(b"\n") + (1 if data and not data.endswith(b"\n") else 0)


def is_source(path):
    return path.endswith(".cc") or path.endswith(".h")


def check_app_lines(source, _build):
    files = [f for f in tree_files(source)
             if f.startswith("app/") and (is_source(f) or os.path.basename(f) == "CMakeLists.txt")]
    counts = [(line_count(os.path.join(source, f)), f) for f in files]
    total = sum(n for n, _ in counts)
    if total <= APP_MAX_LINES:
        print(f"app-lines: app/ totals {total} lines (cap {APP_MAX_LINES})")
        return 0
    print(f"app-lines: FAIL: app/ totals {total} lines, over the cap of {APP_MAX_LINES} by {total - APP_MAX_LINES}:")
    for n, f in sorted(counts, reverse=True):
        print(f"  {f}: {n}")
    return 1


def check_file_lines(source, _build):
    over = []
    for f in tree_files(source):
        if f.split("/", 1)[0] in LIBRARY_DIRS and is_source(f):
            n = line_count(os.path.join(source, f))
            if n > LIBRARY_MAX_LINES:
                over.append((f, n))
    if not over:
        print(f"file-lines: every library source file is at most {LIBRARY_MAX_LINES} lines")
        return 0
    for f, n in over:
        print(f"file-lines: FAIL: {f} has {n} lines, over the cap of {LIBRARY_MAX_LINES}")
    return 1


ADDRESS = re.compile(rb"0x[0-9a-fA-F]{4,}")


def check_ctest_names(_source, build):
    ctest = shutil.which("ctest")
    if ctest is None:
        print("ctest-names: FAIL: no ctest on PATH")
        return 1
    out = subprocess.run([ctest, "--test-dir", build, "-N"], capture_output=True).stdout
    bad = []
    names = 0
    for line in out.split(b"\n"):
        m = re.match(rb"\s*Test\s+#\d+: (.*)$", line)
        if not m:
            continue
        names += 1
        name = m.group(1)
        if any(b < 0x20 or b > 0x7E for b in name):
            bad.append((name, "bytes outside printable ASCII"))
        elif ADDRESS.search(name):
            bad.append((name, "an 0x address"))
    if names == 0:
        print(f"ctest-names: FAIL: `ctest -N` in {build} lists no tests")
        return 1
    if not bad:
        print(f"ctest-names: {names} test names, all printable ASCII without addresses")
        return 0
    for name, why in bad:
        print(f"ctest-names: FAIL: {ascii(name.decode('utf-8', 'replace'))} holds {why}")
    print("  (give parameter structs a PrintTo and keep NO_PRETTY_VALUES in gtest_discover_tests)")
    return 1


def check_clang_format(source, _build):
    tool = shutil.which("clang-format")
    if tool is None:
        print("clang-format: SKIPPED: clang-format is not installed (scripts/install-deps.sh installs it)")
        return SKIP
    files = [f for f in tree_files(source) if is_source(f)]
    bad = set()
    for start in range(0, len(files), 50):
        batch = files[start:start + 50]
        run = subprocess.run([tool, "--dry-run", "-Werror", *batch], cwd=source, capture_output=True, text=True)
        named = set(re.findall(r"^(.+?):\d+:\d+: (?:error|warning):", run.stderr, re.M)) & set(batch)
        if run.returncode != 0 and not named:  # failed for another reason: say so, blame the batch
            print(run.stderr, end="")
            named = set(batch)
        bad |= named
    version = subprocess.run([tool, "--version"], capture_output=True, text=True).stdout.strip()
    if not bad:
        print(f"clang-format: {len(files)} files formatted ({version})")
        return 0
    for f in sorted(bad):
        print(f"clang-format: FAIL: {f} is not formatted (clang-format -i {f})")
    return 1


CHECKS = {
    "app-lines": check_app_lines,
    "file-lines": check_file_lines,
    "ctest-names": check_ctest_names,
    "clang-format": check_clang_format,
}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("check", choices=sorted(CHECKS))
    parser.add_argument("--source", required=True, help="the source tree")
    parser.add_argument("--build", help="the build folder (ctest-names)")
    args = parser.parse_args()
    if args.check == "ctest-names" and not args.build:
        parser.error("ctest-names needs --build")
    return CHECKS[args.check](os.path.abspath(args.source), args.build)


if __name__ == "__main__":
    sys.exit(main())
