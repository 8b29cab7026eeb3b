#!/usr/bin/env python3
"""Every public function's documented return list matches what it returns (issue 11).

Reads the doc comment of every DS_API function in include/dieselsim/*.h (the
list is taken when the test runs, so new functions are covered), takes the
statuses its @return text names (::DS_OK, ::DS_ERR_*; "@return as f()" means
f()'s list), runs the status probe (tests/status_probe.c), which prints one
line "<function> <STATUS>" per status it observed and "MESSAGE-MISSING
<function> <STATUS>" for a failure on a valid handle without a message, and
fails when
  (a) a function returned a status its doc does not list,
  (b) a documented status was never provoked and is not waived below,
  (c) a failure left no message,
  (d) a status-returning function was never called by the probe,
or when the probe fails, prints something else, or a waiver is stale.
Usage: check-return-lists.py PROBE [INCLUDE_DIR]
"""
import os
import pathlib
import re
import subprocess
import sys
import tempfile

# int functions that return a value, not a ds_status.
NOT_STATUS = {
    "ds_version": "the version number",
    "ds_engine_cylinder_count": "a count",
    "ds_cycle_quantity_count": "a count",
}

# Documented statuses the probe cannot provoke through the public API, each
# with the reason.  (function, status); "*" as the function: every function
# that documents the status.  A waiver of a status the probe does provoke, or
# of one no function documents, is a failure: keep this table small.
WAIVERS = {
    ("*", "DS_ERR_NOMEM"): "allocation failure cannot be provoked through the API "
    "(it takes no allocator)",
    ("ds_cylinder_run_periodic", "DS_ERR_NONFINITE"): "a runaway lone cylinder is caught "
    "by its range checks (DS_ERR_PHYSICS) before any value overflows; a random search of "
    "valid inputs found none that gives a non-finite one",
}

DECL = re.compile(r"\bDS_API\b([^;{]*?)\b(ds_\w+)\s*\(([^)]*)\)\s*;", re.S)
COMMENT = re.compile(r"/\*\*((?:(?!\*/).)*)\*/\s*$", re.S)
STATUS = re.compile(r"::(DS_OK|DS_ERR_[A-Z_]+)\b")
# The @return text runs to the next block command (not to an inline "@p name").
RETURN = re.compile(r"@return\b(.*?)(?=[@\\](?:param|return|retval|note|see|brief|since)\b|\Z)",
                    re.S)
AS_REF = re.compile(r"^\s*as\s+(ds_\w+)\(\)")
PROBE_LINE = re.compile(r"^(ds_\w+) (DS_OK|DS_ERR_[A-Z_]+|DS_STATUS_-?\d+)$")
MISSING_LINE = re.compile(r"^MESSAGE-MISSING (ds_\w+) (\S+)$")


def documented(include_dir):
    """{function: set of statuses or ('as', other)}, and problems."""
    docs, problems = {}, []
    headers = sorted(pathlib.Path(include_dir).glob("*.h"))
    if not headers:
        problems.append(f"no headers in {include_dir}")
    for h in headers:
        text = h.read_text()
        for m in DECL.finditer(text):
            ret, name = " ".join(m.group(1).split()), m.group(2)
            line = text.count("\n", 0, m.start()) + 1
            if "*" in ret or ret not in ("int", "ds_status"):
                continue  # pointers, void, size_t: not a status
            if name in NOT_STATUS:
                continue
            c = COMMENT.search(text[: m.start()])
            returns = RETURN.findall(c.group(1)) if c else []
            if not returns:
                problems.append(f"{h.name}:{line}: {name} returns int but has no @return "
                                "list (add one, or add it to NOT_STATUS in this script)")
                continue
            body = " ".join(returns)
            codes = set(STATUS.findall(body))
            ref = AS_REF.match(body)
            if ref and not codes:
                docs[name] = ("as", ref.group(1))
            elif codes:
                docs[name] = codes
            else:
                problems.append(f"{h.name}:{line}: {name}: its @return names no ::DS_ status")
    # resolve "@return as f()"
    for name in list(docs):
        seen, target = {name}, docs[name]
        while isinstance(target, tuple):
            other = target[1]
            if other in seen or other not in docs:
                problems.append(f"{name}: @return refers to {other}(), which has no list")
                target = set()
                break
            seen.add(other)
            target = docs[other]
        docs[name] = set(target)
    for name in NOT_STATUS:
        if not any(re.search(r"\b" + name + r"\s*\(", h.read_text()) for h in headers):
            problems.append(f"NOT_STATUS names {name}, which no header declares")
    return docs, problems


def run_probe(probe):
    """(observed {function: set}, missing-message lines, notes, problems)."""
    observed, missing, notes, problems = {}, [], [], []
    with tempfile.TemporaryDirectory(prefix="ds-status-probe-") as work:
        try:
            r = subprocess.run([os.path.abspath(probe)], cwd=work, capture_output=True,
                               text=True, timeout=300)
        except (OSError, subprocess.TimeoutExpired) as e:
            return observed, missing, notes, [f"the probe did not run: {e}"]
    if r.returncode != 0:
        problems.append(f"the probe exited with {r.returncode}: {r.stderr.strip()}")
    for line in r.stdout.splitlines():
        m = PROBE_LINE.match(line)
        if m:
            observed.setdefault(m.group(1), set()).add(m.group(2))
            continue
        m = MISSING_LINE.match(line)
        if m:
            missing.append((m.group(1), m.group(2)))
            continue
        if line.startswith("#"):
            notes.append(line)
            continue
        problems.append(f"unexpected probe output: {line!r}")
    return observed, missing, notes, problems


def main(probe, include_dir):
    docs, problems = documented(include_dir)
    observed, missing, notes, probe_problems = run_probe(probe)
    problems += probe_problems
    n_doc = n_provoked = n_waived = 0
    used_waivers = set()
    for fn in sorted(docs):
        seen = observed.get(fn)
        if seen is None:
            problems.append(f"(d) {fn}: never called by the probe")
        for st in sorted((seen or set()) - docs[fn]):
            problems.append(f"(a) {fn} returned {st}, which its @return list does not name")
        for st in sorted(docs[fn]):
            n_doc += 1
            key = (fn, st) if (fn, st) in WAIVERS else ("*", st)
            if seen is not None and st in seen:
                n_provoked += 1
                if (fn, st) in WAIVERS:
                    problems.append(f"stale waiver: {fn} {st} is provoked by the probe")
            elif key in WAIVERS:
                n_waived += 1
                used_waivers.add(key)
            elif seen is not None:
                problems.append(f"(b) {fn}: documented {st} was not provoked (and is not "
                                "waived)")
    for fn in sorted(set(observed) - set(docs)):
        problems.append(f"the probe reports {fn}, which is not a documented status-returning "
                        "DS_API function")
    for fn, st in sorted(set(WAIVERS) - used_waivers):
        if fn == "*" and not any(st in docs[f] and st not in observed.get(f, ()) for f in docs):
            problems.append(f"stale waiver: no function leaves {st} unprovoked")
        elif fn != "*" and st not in docs.get(fn, ()):
            problems.append(f"stale waiver: {fn} does not document {st}")
    for fn, st in missing:
        problems.append(f"(c) {fn} failed with {st} on a valid handle and left no message")
    if problems:
        for n in notes:
            print(n)
    for p in problems:
        print(p)
    print(f"return lists: {len(docs)} functions, {n_doc} documented statuses, "
          f"{n_provoked} provoked, {n_waived} waived")
    for key in sorted(used_waivers):
        fns = [key[0]] if key[0] != "*" else \
            [f for f in sorted(docs) if key[1] in docs[f] and key[1] not in observed.get(f, ())
             and (f, key[1]) not in WAIVERS]
        print(f"waived {key[1]} of {', '.join(fns)}: {WAIVERS[key]}")
    return 1 if problems or not docs else 0


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        print(__doc__)
        sys.exit(2)
    here = pathlib.Path(__file__).resolve().parent
    sys.exit(main(sys.argv[1], sys.argv[2] if len(sys.argv) == 3 else
                  here.parent / "include" / "dieselsim"))
