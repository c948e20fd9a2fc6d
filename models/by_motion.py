#!/usr/bin/env python3
"""Held-out error by kind of motion, over the folds of a models/cross_subject.sh run
(docs/results.md, section 2). A clip's motion is the first words of its take's description in
the CMU motion list (cmu_motion_listing.csv: "dance - sideways arabesque, ..." -> "dance");
the motions are then split into those that more than one subject of the dataset performs (when
one of them is held out, another one trained) and those only one subject performs.

usage: models/by_motion.py OUT_DIR [MOTION_LIST_CSV]
"""
import collections
import csv
import json
import re
import sys

TAKE = r"cmu_(?:cc3_|amc2bvh_)?\d+_(\d+)_(\d+)_s\d+"  # cmu_02_02_01_s0, cmu_cc3_002_002_05_s1


def motion(description):
    return re.split(r" - |,|/", description.lower())[0].strip()


def main():
    out = sys.argv[1]
    listing = sys.argv[2] if len(sys.argv) > 2 else "../shared/data/mocap/cmu_motion_listing.csv"
    desc = {}
    for r in csv.DictReader(open(listing)):
        if r["Subject"].isdigit() and r["Trial #"].isdigit():
            desc[(int(r["Subject"]), int(r["Trial #"]))] = r["Motion Description"]
    held = collections.defaultdict(lambda: [0, 0.0, 0.0])  # motion -> frames, sum MPJPE, sum lower body
    performers = collections.defaultdict(set)                # motion -> subjects with a clip of it
    for k in range(5):
        for c in json.load(open("%s/fold%d/eval.json" % (out, k)))["per_clip"]:
            m = re.search(TAKE, c["name"])
            if not m or "armswap" in c["name"]:
                continue
            take = (int(m.group(1)), int(m.group(2)))
            what = motion(desc.get(take, "unknown"))
            performers[what].add(take[0])
            if c["group"] == "heldout":
                h = held[what]
                h[0] += c["frames"]
                h[1] += c["mpjpe_cm"] * c["frames"]
                h[2] += c["lower_body_cm"] * c["frames"]
    total = sum(h[0] for h in held.values())
    print("%-24s %7s %6s  %-22s %6s %6s" % ("motion", "frames", "share", "subjects", "MPJPE", "lower"))
    for what, h in sorted(held.items(), key=lambda x: x[1][1] / x[1][0]):
        print("%-24s %7d %5.1f%%  %-22s %6.2f %6.2f" % (what, h[0], 100.0 * h[0] / total,
                                                     ",".join(map(str, sorted(performers[what]))), h[1] / h[0],
                                                     h[2] / h[0]))
    for name, shared in (("more than one subject", True), ("one subject only", False)):
        sel = [h for what, h in held.items() if (len(performers[what]) > 1) == shared]
        f = sum(h[0] for h in sel)
        if f:
            print("%-24s %7d %5.1f%%  %-22s %6.2f %6.2f" % (name, f, 100.0 * f / total, "", sum(h[1] for h in sel) / f,
                                                         sum(h[2] for h in sel) / f))


if __name__ == "__main__":
    main()
