#!/usr/bin/env python3
"""Checks the documentation's relative links and images (issue 22).

Every relative link `[text](target)` and image `![alt](target)` (and HTML `src=`/`href=`) in
README.md and docs/guide/**/*.md must resolve to a file or folder of the repository, and an
anchor (`page.md#heading` or `#heading`) must name a heading of that page, spelt as GitHub and
mdBook make heading ids (lowercase, punctuation dropped, spaces to hyphens). External links
(http:, https:, mailto:) are not fetched. Code blocks and inline code are skipped.

Usage: python3 scripts/check_doc_links.py [ROOT]   (exit 1 and one line per broken link)
"""

import os
import re
import sys

LINK = re.compile(r"!?\[(?:[^\[\]]|\[[^\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
HTML = re.compile(r"""(?:src|href)\s*=\s*["']([^"']+)["']""")
HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")


def slug(text):
    """The id GitHub and mdBook give a heading."""
    text = re.sub(r"`([^`]*)`", r"\1", text)
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", text)
    text = re.sub(r"<[^>]+>", "", text)
    out = []
    for ch in text.strip().lower():
        if ch.isalnum() or ch in "-_":
            out.append(ch)
        elif ch.isspace():
            out.append("-")
    return "".join(out)


def strip_code(text):
    """The text with fenced code blocks blanked (line numbers kept) and inline code removed."""
    lines = []
    fence = None
    for line in text.split("\n"):
        s = line.lstrip()
        if fence is None and (s.startswith("```") or s.startswith("~~~")):
            fence = s[:3]
            lines.append("")
            continue
        if fence is not None:
            if s.startswith(fence):
                fence = None
            lines.append("")
            continue
        if line.startswith("    ") and not s.startswith(("-", "*", "|")) and (not lines or lines[-1] == "" or lines[-1].startswith("    ")):
            lines.append("")  # an indented code block
            continue
        lines.append(re.sub(r"`[^`]*`", "", line))
    return lines


def anchors(path, cache={}):
    if path not in cache:
        ids = {}
        with open(path, encoding="utf-8") as f:
            for line in strip_code(f.read()):
                m = HEADING.match(line)
                if m:
                    base = slug(m.group(2))
                    n = ids.get(base, 0)
                    ids[base] = n + 1
                    ids.setdefault(base if n == 0 else f"{base}-{n}", 1)  # repeats: -1, -2, …
        cache[path] = set(ids)
    return cache[path]


def doc_files(root):
    files = [os.path.join(root, "README.md")]
    guide = os.path.join(root, "docs", "guide")
    for dirpath, dirnames, filenames in os.walk(guide):
        dirnames[:] = sorted(d for d in dirnames if not os.path.islink(os.path.join(dirpath, d)))
        for name in sorted(filenames):
            if name.endswith(".md"):
                files.append(os.path.join(dirpath, name))
    return files


def check_file(path, root):
    errors = []
    with open(path, encoding="utf-8") as f:
        lines = strip_code(f.read())
    rel = os.path.relpath(path, root)
    for no, line in enumerate(lines, 1):
        targets = [m.group(1) for m in LINK.finditer(line)] + [m.group(1) for m in HTML.finditer(line)]
        for target in targets:
            if re.match(r"^[a-z][a-z0-9+.-]*:", target):
                continue  # http:, https:, mailto:
            file_part, _, anchor = target.partition("#")
            dest = os.path.normpath(os.path.join(os.path.dirname(path), file_part)) if file_part else path
            if not os.path.exists(dest):
                errors.append(f"{rel}:{no}: {target}: no such file {os.path.relpath(dest, root)}")
                continue
            if not os.path.realpath(dest).startswith(os.path.realpath(root) + os.sep):
                errors.append(f"{rel}:{no}: {target}: outside the repository")
                continue
            if anchor:
                if not dest.endswith(".md"):
                    errors.append(f"{rel}:{no}: {target}: an anchor into a file that is not Markdown")
                elif anchor not in anchors(dest):
                    errors.append(f"{rel}:{no}: {target}: no heading #{anchor} in {os.path.relpath(dest, root)}")
    return errors


def main():
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), ".."))
    files = doc_files(root)
    summary = os.path.join(root, "docs", "guide", "SUMMARY.md")
    errors = []
    for path in files:
        errors.extend(check_file(path, root))
    # Every guide page is in the book's table of contents (else mdBook leaves it out).
    if os.path.exists(summary):
        with open(summary, encoding="utf-8") as f:
            listed = {os.path.normpath(os.path.join(os.path.dirname(summary), t)) for t in LINK.findall(f.read())}
        for path in files:
            if path.startswith(os.path.dirname(summary)) and path != summary and os.path.normpath(path) not in listed:
                errors.append(f"{os.path.relpath(path, root)}: not listed in docs/guide/SUMMARY.md")
    else:
        errors.append("docs/guide/SUMMARY.md: missing")
    for e in errors:
        print(e)
    n_links = sum(len(LINK.findall("\n".join(strip_code(open(p, encoding="utf-8").read())))) for p in files)
    print(f"check_doc_links: {len(files)} files, {n_links} links and images, {len(errors)} broken")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
