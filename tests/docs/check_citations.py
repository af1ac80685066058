#!/usr/bin/env python3
"""check_citations.py — every document a file of this repository cites is in the repository.

A clone must be able to follow every citation. The checker scans every git-tracked text file (or, without
.git, every file under the root except build/ and .git/) line by line and reports `file:line: reason` for:

  * a citation of a document that lives outside the repository: `SPEC §…`, `SPEC.md`, `reference/<x>.md`,
    the names of the former external notes (`npsauv.md`, `rt-and-can.md`, `deployment.md`, `seed-paper.md`),
    `../shared`, `shared/reference|golden|paper|hooks/…`, `STYLE.md`, `STYLE lesson N`;
  * an issue number of an external tracker (`issue 4`, `issue #3`, `Issue 12`, `issue-4`, `issues 3`):
    state the requirement itself instead;
  * `docs/<page>.md` that does not exist, or `docs/<page>.md §N[.M]` (and the `, §K` / `–§K` that follow it)
    where the page has no numbered heading `## N. …` / `### N.M …` with that number;
  * in docs/*.md and README.md: a relative markdown link whose target does not exist, and a link to a
    markdown page followed by `§N` that names a missing section.

Exit status 0 when nothing is found, 1 otherwise (findings on stdout), 2 on a usage error.
`--self-test` runs the checker on fixtures (kept as strings in this file, so the scan never sees them as
citations) and fails unless every bad fixture is reported and every good one is not.

Usage: check_citations.py [--root DIR] [--self-test]
Python 3 standard library only.
"""

import argparse
import os
import re
import subprocess
import sys
import tempfile

# Paths (relative to the root, '/'-separated) the scan skips: this checker and its fixture folder.
SKIP_PREFIXES = ("tests/docs/fixtures/",)
SKIP_FILES = ("tests/docs/check_citations.py",)
# Extensions that are never text worth scanning (data, images, archives).
SKIP_EXTENSIONS = (".png", ".jpg", ".jpeg", ".gif", ".pdf", ".xlsx", ".gz", ".xz", ".zip", ".deb", ".bin",
                   ".elf", ".o", ".a", ".so")
# (path, text) pairs a line may contain without being reported. Keep this empty unless a citation is
# really unavoidable; every entry needs a reason next to it.
ALLOWLIST = ()

SECTION = r"(\d+(?:\.\d+)*)"
# Citations of documents outside the repository.
FORBIDDEN = (
    (re.compile(r"(?<![A-Za-z0-9_])SPEC(?![A-Za-z0-9_])"), "cites SPEC (outside the repository)"),
    (re.compile(r"(?<![\w./-])reference/[\w.-]+\.md\b"), "cites reference/*.md (outside the repository)"),
    (re.compile(r"(?<![\w-])(?:npsauv|rt-and-can|deployment|seed-paper)\.md\b"),
     "cites a note outside the repository (its facts are in docs/)"),
    (re.compile(r"\.\./shared\b"), "cites ../shared (outside the repository)"),
    (re.compile(r"(?<![\w.-])shared/(?:reference|golden|paper|hooks)\b"), "cites shared/ (outside the repository)"),
    (re.compile(r"(?<![\w./-])STYLE\.md\b|\bSTYLE lessons? \d"), "cites STYLE (outside the repository)"),
    (re.compile(r"(?i)(?<![a-z])issues?[ -]?#?\d"), "cites an issue number: state the requirement instead"),
    (re.compile(r"(?<![A-Za-z_])[Rr]eference §\s*\d"), "cites 'reference §N': name the docs/ page"),
)
DOCS_CITATION = re.compile(r"(?<![\w./-])docs/([\w.-]+\.md)\b(?:\s*§\s*" + SECTION + ")?")
FOLLOWING_SECTION = re.compile(r"\s*(?:,|/|–|-|and|&)\s*§\s*" + SECTION)
HEADING = re.compile(r"^#{1,6}\s+" + SECTION + r"\.?(?:\s|$)")
MD_LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)(?:\s*§\s*" + SECTION + ")?")
INLINE_CODE = re.compile(r"`[^`]*`")


def tracked_files(root):
    """Relative paths of the files to scan: git-tracked files if root is a git work tree, else a walk."""
    if os.path.isdir(os.path.join(root, ".git")):
        try:
            out = subprocess.run(["git", "-C", root, "ls-files", "-z"], check=True, capture_output=True).stdout
            return sorted(p for p in out.decode("utf-8", "surrogateescape").split("\0") if p)
        except (OSError, subprocess.CalledProcessError):
            pass  # no git: fall back to the walk
    paths = []
    for dirpath, dirnames, filenames in os.walk(root):
        rel_dir = os.path.relpath(dirpath, root)
        if rel_dir == ".":
            dirnames[:] = [d for d in dirnames if d not in ("build", ".git")]
        dirnames.sort()
        for name in sorted(filenames):
            paths.append(os.path.normpath(os.path.join(rel_dir, name)).replace(os.sep, "/"))
    return paths


def skipped(rel):
    return rel in SKIP_FILES or rel.startswith(SKIP_PREFIXES) or rel.lower().endswith(SKIP_EXTENSIONS)


def read_text(path):
    """The file's lines, or None for a binary or unreadable file."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError:
        return None
    if b"\0" in data:
        return None
    try:
        return data.decode("utf-8").splitlines()
    except UnicodeDecodeError:
        return None


class Sections:
    """Numbered headings of markdown pages, read once per page."""

    def __init__(self):
        self._cache = {}

    def of(self, path):
        if path not in self._cache:
            numbers = set()
            in_fence = False
            for line in read_text(path) or []:
                if line.lstrip().startswith("```"):
                    in_fence = not in_fence
                    continue
                m = None if in_fence else HEADING.match(line)
                if m:
                    numbers.add(m.group(1))
            self._cache[path] = numbers
        return self._cache[path]


def section_chain(line, first, end):
    """The cited section numbers: `first` and every `, §K` / `–§K` / `and §K` right after position end."""
    numbers = [first] if first else []
    pos = end
    while first:
        m = FOLLOWING_SECTION.match(line, pos)
        if not m:
            break
        numbers.append(m.group(1))
        pos = m.end()
    return numbers


def check_sections(page_path, page_label, numbers, sections, report):
    if not numbers:
        return
    have = sections.of(page_path)
    for n in numbers:
        if n not in have:
            report(f"{page_label} has no section §{n} (no heading numbered {n})")


def check_line(rel, line, root, sections, report):
    for pattern, reason in FORBIDDEN:
        m = pattern.search(line)
        if m and not any(rel == p and text in line for p, text in ALLOWLIST):
            report(f"{reason}: '{m.group(0)}'")
    for m in DOCS_CITATION.finditer(line):
        page = m.group(1)
        page_path = os.path.join(root, "docs", page)
        if not os.path.isfile(page_path):
            report(f"cites docs/{page}, which does not exist")
            continue
        check_sections(page_path, f"docs/{page}", section_chain(line, m.group(2), m.end()), sections, report)


def check_markdown_links(rel, lines, root, sections, report_at):
    """Relative links of a markdown page resolve; a link followed by §N names an existing section."""
    base = os.path.dirname(os.path.join(root, rel))
    in_fence = False
    for number, line in enumerate(lines, 1):
        if line.lstrip().startswith("```"):
            in_fence = not in_fence
            continue
        if in_fence:
            continue
        text = INLINE_CODE.sub(lambda c: " " * len(c.group(0)), line)
        for m in MD_LINK.finditer(text):
            target = m.group(1)
            if re.match(r"^[a-zA-Z][a-zA-Z0-9+.-]*:", target) or target.startswith("#"):
                continue  # a URL, mailto: or an anchor on the same page
            path = os.path.normpath(os.path.join(base, target.split("#", 1)[0]))
            if not os.path.exists(path):
                report_at(number, f"link target '{target}' does not exist")
                continue
            if path.endswith(".md") and os.path.isfile(path):
                numbers = section_chain(text, m.group(2), m.end())
                label = os.path.relpath(path, root).replace(os.sep, "/")
                check_sections(path, label, numbers, sections, lambda msg: report_at(number, msg))


def scan(root):
    """All findings under root, as 'path:line: reason' strings."""
    findings = []
    sections = Sections()
    for rel in tracked_files(root):
        if skipped(rel):
            continue
        lines = read_text(os.path.join(root, rel))
        if lines is None:
            continue
        for number, line in enumerate(lines, 1):
            check_line(rel, line, root, sections, lambda msg, n=number: findings.append(f"{rel}:{n}: {msg}"))
        if rel.endswith(".md") and (rel.startswith("docs/") or rel == "README.md"):
            check_markdown_links(rel, lines, root, sections, lambda n, msg: findings.append(f"{rel}:{n}: {msg}"))
    return findings


# ---- self-test ----------------------------------------------------------------------------------------
# Fixtures are assembled from pieces so that this file never contains a bad citation itself.
_S = "SP" + "EC"
_R = "refer" + "ence/"
_I = "iss" + "ue"
FIXTURE_PAGE = "# A page\n\n## 1. One\n\n### 1.2 One two\n\n## 3. Three\n\nSee [other](other.md) and [gone](gone.md).\n"
BAD_LINES = (
    f"// Foo.hpp — the loop ({_S} §5).",
    f"# see ../{_S}.md",
    f"// values of {_R}npsauv.md §9.2",
    "// checklist of rt-and-can" + ".md §2",
    "see ../sha" + "red/golden/x.csv",
    f"// ({_I} 4 acceptance 3)",
    f"# {_I.capitalize()} #12 asks for it",
    f"// the {_I}-4 groups",
    "// (refer" + "ence §6 item 1)",
    "// STY" + "LE lesson 9",
    "// docs/nowhere.md §1",
    "// docs/page.md §2",
    "// docs/page.md §1.3",
    "// docs/page.md §1, §4",
    "// docs/page.md §1–§5",
)
GOOD_LINES = (
    "// docs/page.md §1 and docs/page.md §1.2, §3",
    "// docs/page.md (no section)",
    '#include "core/reference/ReferenceParams.hpp"',
    "// firmware/core/reference/ holds the generator",
    "// uf-mil/mil2 PR #570, ArduPilot #34439, tissue 4, specification",
    "// paper §5, Fossen 2021 §10.3 (other documents' sections are not checked)",
    "// MSS npsauv.m @736a3d1 (a MATLAB file, not a note)",
)


def self_test():
    """Fail unless each bad fixture line gives a finding and no good one does; also checks md links."""
    failures = []
    with tempfile.TemporaryDirectory() as root:
        os.makedirs(os.path.join(root, "docs"))
        with open(os.path.join(root, "docs", "page.md"), "w", encoding="utf-8") as f:
            f.write(FIXTURE_PAGE)
        with open(os.path.join(root, "docs", "other.md"), "w", encoding="utf-8") as f:
            f.write("# Other\n\n[page §3](page.md) §3, [page](page.md) §9\n")
        with open(os.path.join(root, "src.txt"), "w", encoding="utf-8") as f:
            f.write("\n".join(BAD_LINES + GOOD_LINES) + "\n")
        findings = scan(root)
    by_line = {}
    for item in findings:
        path, line, msg = item.split(":", 2)
        by_line.setdefault((path, int(line)), []).append(msg)
    for i, text in enumerate(BAD_LINES, 1):
        if ("src.txt", i) not in by_line:
            failures.append(f"bad fixture not reported: {text!r}")
    for i, text in enumerate(GOOD_LINES, len(BAD_LINES) + 1):
        if ("src.txt", i) in by_line:
            failures.append(f"good fixture reported: {text!r}: {by_line[('src.txt', i)]}")
    expect_md = {("docs/page.md", 9): "gone.md", ("docs/other.md", 3): "§9"}
    for key, word in expect_md.items():
        if not any(word in m for m in by_line.get(key, [])):
            failures.append(f"markdown fixture {key} not reported (expected '{word}')")
    for item in findings:
        print(f"  (fixture finding) {item}")
    for f in failures:
        print(f"SELF-TEST FAILURE: {f}")
    print("self-test:", "FAILED" if failures else f"passed ({len(findings)} findings on the bad fixtures)")
    return 1 if failures else 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    default_root = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
    parser.add_argument("--root", default=default_root, help="repository root (default: two levels up)")
    parser.add_argument("--self-test", action="store_true", help="run the checker on its fixtures")
    args = parser.parse_args()
    if args.self_test:
        return self_test()
    if not os.path.isdir(args.root):
        print(f"error: {args.root}: not a directory", file=sys.stderr)
        return 2
    findings = scan(args.root)
    for item in findings:
        print(item)
    if findings:
        print(f"{len(findings)} citation(s) a clone cannot follow; the facts belong in docs/ (docs/README.md)")
        return 1
    print("every citation resolves inside the repository")
    return 0


if __name__ == "__main__":
    sys.exit(main())
