#!/usr/bin/env python3
"""Checks that the layers point down (README, "Architecture").

usage: check_layers.py --source DIR --map "core:;io:core;..." LAYER=LIBRARY.a ...

Two checks, both needed: a header-only call is invisible to the linker, and an include
can hide behind another header.
1. Includes. A file in src/LAYER/ (tests aside) may include "shankcal/X.h" public headers
   and "L/..." internal headers only of LAYER itself and the layers it depends on (and so
   on down). Each public header belongs to the layer that implements it (PUBLIC_HEADERS).
2. Symbols. Every shankcal symbol that LAYER's library needs is defined in LAYER or in a
   layer below it (nm on the static libraries).
Prints each violation with its file; exits 1 on any.
"""
import argparse, os, re, subprocess, sys

# Public header -> the layer whose library implements it.
PUBLIC_HEADERS = {
    "angles.h": "core", "recording.h": "core", "windows.h": "core", "stl.h": "core",
    "uniform_bspline.h": "core", "errors.h": "core", "calibration_model.h": "core",
    "calibration_options.h": "core", "leg_frame.h": "core", "calibration_result.h": "core", "grid_result.h": "core",
    "axis_mapping.h": "io", "csv_reader.h": "io", "calibration_file.h": "io",
    "result_io.h": "io", "output_files.h": "io", "apply.h": "io", "recording_arrays.h": "io",
    "file_digest.h": "io",
    "grid_search.h": "estimators", "window_classification.h": "estimators",
    "calibration.h": "calibration",
    "report.h": "report",
    "simulator.h": "sim",
}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def closure(deps, layer):
    seen, todo = set(), [layer]
    while todo:
        current = todo.pop()
        if current in seen:
            continue
        seen.add(current)
        todo.extend(deps.get(current, []))
    return seen


def check_includes(source, deps, layers):
    problems = []
    for path in sorted(os.listdir(os.path.join(source, "include", "shankcal"))):
        if path not in PUBLIC_HEADERS:
            problems.append(f"include/shankcal/{path}: not assigned to a layer in check_layers.py")
    for layer in layers + ["cli"]:
        allowed = closure(deps, layer) if layer != "cli" else set(layers) | {"cli"}
        folder = os.path.join(source, "src", layer)
        files = [os.path.join(folder, f) for f in sorted(os.listdir(folder))
                 if f.endswith((".h", ".cc")) and not f.endswith("_test.cc")]
        if layer == "core":  # public headers implemented by a layer include only below it
            files += [os.path.join(source, "include", "shankcal", f) for f in PUBLIC_HEADERS
                      if os.path.exists(os.path.join(source, "include", "shankcal", f))]
        for path in files:
            own = layer
            if "/include/shankcal/" in path:
                own = PUBLIC_HEADERS[os.path.basename(path)]
                allowed_here = closure(deps, own)
            else:
                allowed_here = allowed
            text = open(path, encoding="utf-8").read()
            for name in INCLUDE.findall(text):
                if name.startswith("shankcal/"):
                    target = PUBLIC_HEADERS.get(name[len("shankcal/"):])
                elif "/" in name:
                    target = name.split("/")[0]
                else:
                    continue  # a header beside the file
                if target is None:
                    problems.append(f"{os.path.relpath(path, source)}: includes unknown {name}")
                elif target not in allowed_here:
                    problems.append(f"{os.path.relpath(path, source)}: layer '{own}' includes "
                                    f"{name} of layer '{target}', which it does not depend on")
    return problems


def symbols(library):
    out = subprocess.run(["nm", "-C", "--defined-only", library], capture_output=True,
                         text=True, check=True).stdout
    defined = {line.split(" ", 2)[2] for line in out.splitlines()
               if re.match(r"^[0-9a-f]+ [TWBDRVu] ", line)}
    out = subprocess.run(["nm", "-C", "--undefined-only", library], capture_output=True,
                         text=True, check=True).stdout
    undefined = {line.split("U ", 1)[1] for line in out.splitlines() if " U " in line}
    return defined, undefined


def check_symbols(deps, libraries):
    problems = []
    table = {layer: symbols(path) for layer, path in libraries.items()}
    for layer, (defined, undefined) in table.items():
        below = set()
        for other in closure(deps, layer):
            below |= table[other][0]
        for name in sorted(undefined):
            if not name.startswith("shankcal::") or name in below:
                continue
            owner = [other for other, (d, _) in table.items() if name in d]
            where = f" (defined in '{owner[0]}')" if owner else ""
            problems.append(f"library of layer '{layer}' needs {name}{where}, "
                            "which no layer it depends on defines")
    return problems


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--source", required=True)
    parser.add_argument("--map", required=True)
    parser.add_argument("libraries", nargs="*")
    args = parser.parse_args()
    deps = {}
    for entry in args.map.split(";"):
        if not entry:
            continue
        layer, _, below = entry.partition(":")
        deps[layer] = [d for d in below.split(",") if d]
    layers = list(deps)
    libraries = dict(item.split("=", 1) for item in args.libraries)
    problems = check_includes(args.source, deps, layers)
    if libraries:
        problems += check_symbols(deps, libraries)
    for line in problems:
        print("layers:", line)
    print(f"layers: {len(layers)} layers, {len(problems)} violations")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
