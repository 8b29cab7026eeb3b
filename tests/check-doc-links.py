#!/usr/bin/env python3
"""Every cross-reference of the documentation resolves: in README.md,
bindings/python/README.md, CHANGELOG.md and docs/**/*.md,
- markdown links [text](target) to a file of the repository (relative to
  the page) exist, and a #fragment names a heading of the target page;
- file references in backticks (`lib/solver/integrator.c`, `docs/*.md`,
  `tests/bench/bench_cylinder`) exist in the repository (a glob matches
  something; a program may be named without its .c/.py/.sh); paths in a
  build tree, an install prefix or outside the repository are not checked;
- a bare page name (calibration.md, physics.md) names a page that exists
  beside the citing page, in docs/ or in docs/physics/.
Usage: check-doc-links.py SOURCE_ROOT; prints one line per broken reference."""
import glob
import os
import re
import sys

root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else ".")
pages = [os.path.join(root, p) for p in ("README.md", "CHANGELOG.md",
                                          "bindings/python/README.md")]
pages += sorted(glob.glob(os.path.join(root, "docs", "**", "*.md"), recursive=True))

LINK = re.compile(r"(?<!!)\[([^\]]*)\]\(([^)\s]+)\)|!\[[^\]]*\]\(([^)\s]+)\)")
CODE = re.compile(r"`([^`\n]+)`")
BARE_MD = re.compile(r"(?<![\w/.\[(`-])([A-Za-z0-9_-]+\.md)\b")
EXTS = (".c", ".h", ".md", ".py", ".sh", ".txt", ".build", ".csv", ".map", ".png", ".in",
        ".supp", ".abi", ".suppr", ".cpp", ".toml", ".bin")
SKIP_PREFIX = ("build", "out/", "/", "$", "~", "PREFIX", "http", "subprojects/", "..",
               "meson-", "site-packages")


def slug(heading):
    s = heading.strip().lower()
    s = re.sub(r"[^\w\- ]", "", s)
    return s.replace(" ", "-")


def anchors(path):
    out = set()
    with open(path, encoding="utf-8") as f:
        in_code = False
        for line in f:
            if line.startswith("```"):
                in_code = not in_code
            if not in_code and line.startswith("#"):
                out.add(slug(line.lstrip("#")))
    return out


def strip_code_blocks(text):
    return re.sub(r"^```.*?^```", "", text, flags=re.S | re.M)


def exists_in_repo(ref, page_dir):
    for base in (root, page_dir):
        p = os.path.join(base, ref)
        if any(c in ref for c in "*?["):
            if glob.glob(p):
                return True
            continue
        if os.path.exists(p):
            return True
        if not os.path.splitext(ref)[1]:
            if any(os.path.exists(p + e) for e in (".c", ".py", ".sh")):
                return True
            # a built program: build/<dir>/<name> from <dir>/<name>.c or <dir>/*/<name>.c
            d, name = os.path.split(p)
            if glob.glob(os.path.join(d, "*", name + ".c")):
                return True
    return False


errors = []
links = refs = 0
for page in pages:
    if not os.path.exists(page):
        continue
    rel = os.path.relpath(page, root)
    page_dir = os.path.dirname(page)
    text = open(page, encoding="utf-8").read()
    prose = strip_code_blocks(text)
    for m in LINK.finditer(prose):
        target = m.group(2) or m.group(3)
        if re.match(r"[a-z]+:", target):
            continue  # http:, https:, mailto:
        links += 1
        path, _, frag = target.partition("#")
        dest = os.path.normpath(os.path.join(page_dir, path)) if path else page
        if not os.path.exists(dest):
            errors.append("%s: link to %s: no such file" % (rel, target))
        elif frag and dest.endswith(".md") and frag not in anchors(dest):
            errors.append("%s: link to %s: no heading #%s there" % (rel, target, frag))
    no_links = LINK.sub(" ", prose)
    for m in CODE.finditer(no_links):
        token = m.group(1).strip().rstrip(".,;:")
        token = token.split()[0] if token.split() else token
        if token.startswith(("shared/", "../shared/")):
            # the project's shared folder, beside the repository (not in it)
            shared = token.split("shared/", 1)[1]
            if os.path.isdir(os.path.join(os.path.dirname(root), "shared")):
                refs += 1
                if not os.path.exists(os.path.join(os.path.dirname(root), "shared", shared)):
                    errors.append("%s: `%s`: not in the shared folder beside the repository"
                                  % (rel, token))
            continue
        if "/" not in token or token.startswith(SKIP_PREFIX) or "(" in token or "=" in token \
                or "..." in token or "<" in token:
            continue  # not a path, a build or install path, a placeholder, another project's
        if not (token.endswith(EXTS) or token.endswith("/") or "*" in token
                or re.match(r"^(lib|tests|examples|docs|include|bindings)/[\w./*-]+$", token)):
            continue
        refs += 1
        if not exists_in_repo(token.rstrip("/"), page_dir):
            errors.append("%s: `%s`: no such file in the repository" % (rel, token))
    for m in BARE_MD.finditer(CODE.sub(" ", no_links)):
        name = m.group(1)
        refs += 1
        if name == "README.md" or not any(os.path.exists(os.path.join(d, name)) for d in
                                          (page_dir, os.path.join(root, "docs"),
                                           os.path.join(root, "docs", "physics"), root)):
            if name != "README.md":
                errors.append("%s: %s: no such page" % (rel, name))

for e in errors:
    print(e)
print("%d pages, %d links, %d file references: %d broken"
      % (len(pages), links, refs, len(errors)))
sys.exit(1 if errors else 0)
