#!/usr/bin/python3
"""Other recordings of the same kinds: each shared recording reversed in time and mirrored.

usage: realdata_variants.py OUT_DIR [--realdata DIR] [--keep-originals] [--half-rate]

Writes two copies of every recording in DIR (default ../shared/realdata) into OUT_DIR, in
the file's own axes and with its own header, named so that realdata_benchmark.py maps them
as their source (the kind's prefix is kept):
- `_rev`: played backwards. t' = t_last - t (rows reversed), the gyro negated (a rotation
  run backwards), the accelerometer as it is (acceleration is even in time); labels
  reversed alike. Its bias is the original's, negated; its sway, strides and coning run the
  other way, and a phone's late-sample bursts (RealWorld) come before their long step.
- `_mir`: the mirror image about the medio-lateral axis, as the same sensor on the other
  leg: with M the reflection of that axis, the accelerometer (a vector) becomes M a and the
  gyro (an axial vector) det(M) M w. The flexion axis stays the medio-lateral one, and the
  offset theta becomes -theta: a +3 deg step injected into the copy is a -3 deg step
  injected into the original, seen in the mirror.
- `_half` (with `--half-rate`): every other row, as the same logger set to half its rate
  would write it (NCSU at 20 Hz, HuGaDB at 30, RealWorld at about 25 with its bursts
  broken up), labels as they are.
The medio-lateral axis per kind is SOURCES.md's: file x for NCSU and RealWorld, file y for
HuGaDB and gaitmap. `--keep-originals` links the originals in too, for one benchmark run
over all of them:

    realdata_variants.py /tmp/variants --keep-originals
    realdata_benchmark.py build/shankcal --realdata /tmp/variants --out variants.md

The benchmark's targets are then counted on three times as many recordings, none of them
what the estimator was developed on in exactly that form (benchmarks/README.md, "A
drifting random walk").
"""
import argparse
import os
import sys

import numpy as np

# File-name prefix -> index of the medio-lateral axis in the file's own (x, y, z).
MEDIO_LATERAL_AXIS = {"ncsu_": 0, "realworld_": 0, "hugadb_": 1, "gaitmap_": 1}


def tagged_name(stem, tag):
    """The stem with _TAG before a trailing rate part (`..._40hz`), else at the end."""
    parts = stem.split("_")
    if parts[-1].endswith("hz"):
        return "_".join(parts[:-1] + [tag, parts[-1]])
    return stem + "_" + tag


def write_csv(path, header, data, label_column):
    formats = ["%.6f"] + ["%.7f"] * 6 + (["%d"] if label_column else [])
    with open(path, "w") as f:
        f.write(header + "\n")
        np.savetxt(f, data, fmt=formats, delimiter=",")


def write_labels(path, labels):
    with open(path, "w") as f:
        f.write("t,label\n")
        np.savetxt(f, labels, fmt=["%.3f", "%d"], delimiter=",")


def main(argv):
    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("out_dir")
    p.add_argument("--realdata", default=os.path.join(repo, "..", "shared", "realdata"))
    p.add_argument("--keep-originals", action="store_true",
                   help="also link the original recordings into OUT_DIR")
    p.add_argument("--half-rate", action="store_true",
                   help="also write _half, every other row of each recording")
    args = p.parse_args(argv)
    if not os.path.isdir(args.realdata):
        p.error(f"{args.realdata}: no such folder")
    os.makedirs(args.out_dir, exist_ok=True)

    for f in sorted(os.listdir(args.realdata)):
        if not f.endswith(".csv") or f.endswith(".labels.csv"):
            continue
        axis = next((a for pre, a in MEDIO_LATERAL_AXIS.items() if f.startswith(pre)), None)
        if axis is None:
            print(f"skipped {f}: no medio-lateral axis known for it", file=sys.stderr)
            continue
        source = os.path.join(args.realdata, f)
        with open(source) as fh:
            header = fh.readline().strip()
        columns = header.split(",")
        if columns[:7] != ["t", "gx", "gy", "gz", "ax", "ay", "az"]:
            p.error(f"{source}: header {header!r}, expected t,gx,gy,gz,ax,ay,az[,label]")
        label_column = len(columns) == 8
        data = np.loadtxt(source, delimiter=",", skiprows=1, ndmin=2)
        stem = f[:-len(".csv")]
        label_path = os.path.join(args.realdata, stem + ".labels.csv")
        labels = (np.loadtxt(label_path, delimiter=",", skiprows=1, ndmin=2)
                  if os.path.exists(label_path) else None)

        t_last = data[-1, 0]
        backwards = data[::-1].copy()
        backwards[:, 0] = t_last - backwards[:, 0]
        backwards[:, 1:4] *= -1.0
        name = tagged_name(stem, "rev")
        write_csv(os.path.join(args.out_dir, name + ".csv"), header, backwards, label_column)
        if labels is not None:
            reversed_labels = labels[::-1].copy()
            reversed_labels[:, 0] = t_last - reversed_labels[:, 0]
            write_labels(os.path.join(args.out_dir, name + ".labels.csv"),
                         reversed_labels[reversed_labels[:, 0] >= 0.0])

        mirrored = data.copy()
        mirrored[:, 4 + axis] *= -1.0          # M a
        for other in range(3):                 # det(M) M w: the other two axes flip
            if other != axis:
                mirrored[:, 1 + other] *= -1.0
        name = tagged_name(stem, "mir")
        write_csv(os.path.join(args.out_dir, name + ".csv"), header, mirrored, label_column)
        if labels is not None:
            write_labels(os.path.join(args.out_dir, name + ".labels.csv"), labels)

        if args.half_rate:
            name = tagged_name(stem, "half")
            write_csv(os.path.join(args.out_dir, name + ".csv"), header, data[::2], label_column)
            if labels is not None:
                write_labels(os.path.join(args.out_dir, name + ".labels.csv"), labels)

        if args.keep_originals:
            for path in [source] + ([label_path] if labels is not None else []):
                link = os.path.join(args.out_dir, os.path.basename(path))
                if not os.path.exists(link):
                    os.symlink(os.path.abspath(path), link)
        print(f"{f}: _rev, _mir{', _half' if args.half_rate else ''} written", file=sys.stderr)


if __name__ == "__main__":
    main(sys.argv[1:])
