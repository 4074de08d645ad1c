#!/usr/bin/env python3
"""Compares two folders written by benchmarks/regression.sh (before and after a change).

usage: regression_compare.py BEFORE_DIR AFTER_DIR

Every file must be byte-identical, except:
- OUT.json: solver.time_s is left out; under "options", a key that only AFTER has is
  listed as added (a newly recorded option), not as a difference;
- the HTML reports and stdout/stderr: solver times are masked, and in a report the rows
  of the options that only AFTER's JSON records (its options table and embedded JSON).
Prints one line per file that differs and a summary; exits 1 when anything differs.
"""
import difflib, json, os, re, sys

TIME_PATTERNS = [
    (re.compile(r'("time_s":\s*)[-0-9.eE+]+'), r"\1T"),
    (re.compile(r"Ceres iterations, [0-9.]+ s\."), "Ceres iterations, T s."),
    (re.compile(r'(&quot;time_s&quot;: )[-0-9.eE+]+'), r"\1T"),
    (re.compile(r'(<th>time_s</th><td class="text">)[-0-9.eE+]+'), r"\1T"),
    (re.compile(r"\b[0-9]+(\.[0-9]+)? s\b(?= (solver|total|wall))"), "T s"),
]

def mask(text):
    for pattern, replacement in TIME_PATTERNS:
        text = pattern.sub(replacement, text)
    return text

def strip_json(doc, added, prefix=""):
    doc = json.loads(doc) if isinstance(doc, str) else doc
    if isinstance(doc.get("solver"), dict):
        doc["solver"].pop("time_s", None)
    return doc

def drop_options(html, keys):
    for key in keys:
        html = re.sub(r"<tr><th>%s</th><td[^>]*>[^<]*</td></tr>" % re.escape(key), "", html)
        html = re.sub(r"\n\s*&quot;%s&quot;: [^\n]*" % re.escape(key), "", html)
    return html

def added_options(before, after, case):
    try:
        a = json.load(open(os.path.join(before, case + ".json"))).get("options", {})
        b = json.load(open(os.path.join(after, case + ".json"))).get("options", {})
    except (OSError, ValueError):
        return []
    return sorted(set(b) - set(a))

def compare_json(a_text, b_text, name, notes):
    a, b = strip_json(a_text, None), strip_json(b_text, None)
    a_opts, b_opts = a.pop("options", {}), b.pop("options", {})
    added = sorted(set(b_opts) - set(a_opts))
    if added:
        notes.append(f"{name}: options added: {', '.join(added)}")
    problems = []
    for key in sorted(set(a_opts)):
        if key not in b_opts:
            problems.append(f"option {key} removed")
        elif a_opts[key] != b_opts[key]:
            problems.append(f"option {key}: {a_opts[key]!r} -> {b_opts[key]!r}")
    if a != b:
        for key in sorted(set(a) | set(b)):
            if a.get(key) != b.get(key):
                problems.append(f"key {key} differs")
    return problems

def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    before, after = sys.argv[1], sys.argv[2]
    names = sorted(set(os.listdir(before)) | set(os.listdir(after)))
    differ, notes, same = [], [], 0
    for name in names:
        pa, pb = os.path.join(before, name), os.path.join(after, name)
        if not os.path.exists(pa) or not os.path.exists(pb):
            differ.append(f"{name}: only in {'after' if os.path.exists(pb) else 'before'}")
            continue
        a = open(pa, "rb").read()
        b = open(pb, "rb").read()
        if a == b:
            same += 1
            continue
        if name.endswith(".json"):
            problems = compare_json(a.decode(), b.decode(), name, notes)
            if problems:
                differ.append(f"{name}: " + "; ".join(problems[:5]))
            else:
                same += 1
            continue
        if name.endswith((".html", ".stdout", ".stderr")):
            ma, mb = mask(a.decode(errors="replace")), mask(b.decode(errors="replace"))
            if name.endswith(".report.html"):
                keys = added_options(before, after, name[: -len(".report.html")])
                mb = drop_options(mb, keys)
                # The embedded JSON's last option loses its comma when a later one goes.
                ma, mb = re.sub(r",(\n\s*\})", r"\1", ma), re.sub(r",(\n\s*\})", r"\1", mb)
            if ma == mb:
                same += 1
                continue
            diff = list(difflib.unified_diff(ma.splitlines(), mb.splitlines(), lineterm="", n=0))
            changed = [line for line in diff if line[:1] in "+-" and not line.startswith(("+++", "---"))]
            differ.append(f"{name}: {len(changed)} lines differ, first: "
                          + " | ".join(line[:160] for line in changed[:2]))
            continue
        differ.append(f"{name}: bytes differ")
    for line in notes:
        print("note:", line)
    for line in differ:
        print("DIFFERS:", line)
    print(f"regression: {same} of {len(names)} files identical (timings aside), {len(differ)} differ")
    sys.exit(1 if differ else 0)

if __name__ == "__main__":
    main()
