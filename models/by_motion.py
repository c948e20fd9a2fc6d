#!/usr/bin/env python3
"""Held-out error by kind of motion, over the folds of a models/cross_subject.sh run
(docs/results.md, section 2). A clip's motion is the first words of its take's description in
the CMU motion list (cmu_motion_listing.csv: "dance - sideways arabesque, ..." -> "dance");
the motions are then split into those that more than one subject of the dataset performs (when
one of them is held out, another one trained) and those only one subject performs.

usage: models/by_motion.py OUT_DIR [MOTION_LIST_CSV]

With --bodies FOLD_DIR (a fold of models/cross_dataset.sh) it compares the bodies evaluated on that
fold's held-out clips (network with the leg fix, network alone, IK peer, mean pose) per motion;
an HDM05 clip's motion is the take's name without its counts (HDM_mm_squat3Reps_011 -> squat,
HDM_tr_depositFloorR_032 -> depositFloorR), a CMU clip's as above. --summary prints the fold's
totals instead: MPJPE, upper / lower body, hands, jitter and foot sliding beside the ground
truth's, and the still stance of the held-out clips and of their still-stance variant.

usage: models/by_motion.py --bodies FOLD_DIR [--summary] [MOTION_LIST_CSV]
"""
import collections
import csv
import json
import re
import sys

TAKE = r"cmu_(?:cc3_|amc2bvh_)?\d+_(\d+)_(\d+)_s\d+"  # cmu_02_02_01_s0, cmu_cc3_002_002_05_s1


def motion(description):
    return re.split(r" - |,|/", description.lower())[0].strip()


HDM05 = r"HDM_[a-z]{2}_([A-Za-z]+?)(?:\d|_)"  # HDM_mm_squat3Reps_011_120 -> squat
BODIES = [("network + leg fix", "eval.json"), ("network alone", "nofix.json"), ("IK peer", "ik.json"),
          ("mean pose", "mean.json")]
STILL = [("network + leg fix", "still.json"), ("network alone", "still-nofix.json"), ("IK peer", "still-ik.json")]


def listing_descriptions(listing):
    desc = {}
    for r in csv.DictReader(open(listing)):
        if r["Subject"].isdigit() and r["Trial #"].isdigit():
            desc[(int(r["Subject"]), int(r["Trial #"]))] = r["Motion Description"]
    return desc


def clip_motion(name, label, desc):
    m = re.search(HDM05, name)
    if m:
        return m.group(1)
    m = re.search(TAKE, name)
    if m:
        return motion(desc.get((int(m.group(1)), int(m.group(2))), "unknown"))
    return label


def heldout(path):
    return json.load(open(path))["groups"]["heldout"]


def summary(fold):
    print("%-18s %7s %6s %6s %6s %6s %13s %13s %13s %13s" % (
        "body", "frames", "MPJPE", "upper", "lower", "hands", "jitter (GT)", "sliding (GT)", "still drift",
        "still lift"))
    for body, f in BODIES:
        h = heldout("%s/%s" % (fold, f))
        print("%-18s %7d %6.2f %6.2f %6.2f %6.2f %6.0f (%4.0f) %6.2f (%4.2f) %6.2f/%5.2f %6.2f/%5.2f" % (
            body, h["frames"], h["mpjpe_cm"], h["upper_body_cm"], h["lower_body_cm"], h["hand_error_cm"],
            h["jitter"], h["jitter_gt"], h["foot_sliding_cm_s"], h["foot_sliding_gt_cm_s"], h["still_drift_cm"],
            h["still_drift_mean_cm"], h["still_lift_cm"], h["still_lift_mean_cm"]))
    print("still-stance variant of the held-out clips (drift, lift: worst clip / frame-weighted mean cm; "
          "clips over 2 cm of the clips with still frames)")
    print("%-18s %6s %7s %6s %6s %13s %13s %10s" % ("body", "clips", "still", "MPJPE", "lower", "drift", "lift",
                                                   "over 2 cm"))
    for body, f in STILL:
        d = json.load(open("%s/%s" % (fold, f)))
        h = d["groups"]["heldout"]
        clips = [c for c in d["per_clip"] if c["group"] == "heldout" and c["still_frames"] > 0]
        over = sum(1 for c in clips if c["still_drift_cm"] > 2 or c["still_lift_cm"] > 2)
        print("%-18s %6d %7d %6.2f %6.2f %6.2f/%5.2f %6.2f/%5.2f %4d of %d" % (
            body, h["clips"], h["still_frames"], h["mpjpe_cm"], h["lower_body_cm"], h["still_drift_cm"],
            h["still_drift_mean_cm"], h["still_lift_cm"], h["still_lift_mean_cm"], over, len(clips)))


def bodies(fold, listing):
    desc = listing_descriptions(listing)
    rows = collections.defaultdict(lambda: collections.defaultdict(lambda: [0, 0.0, 0.0, 0.0, 0.0, 0]))
    for body, f in BODIES:
        for c in json.load(open("%s/%s" % (fold, f)))["per_clip"]:
            if c["group"] != "heldout":
                continue
            r = rows[clip_motion(c["name"], c["label"], desc)][body]
            r[0] += c["frames"]
            r[1] += c["mpjpe_cm"] * c["frames"]
            r[2] += c["upper_body_cm"] * c["frames"]
            r[3] += c["lower_body_cm"] * c["frames"]
            r[4] += c["hand_error_cm"] * c["frames"]
            r[5] += 1
    for body, f in STILL:  # the still-stance variant: worst drift / lift of the motion's clips
        for c in json.load(open("%s/%s" % (fold, f)))["per_clip"]:
            if c["group"] == "heldout" and c["still_frames"] > 0:
                w = rows[clip_motion(c["name"], c["label"], desc)]["still " + body]
                w[1] = max(w[1], c["still_drift_cm"])
                w[2] = max(w[2], c["still_lift_cm"])
    fix = BODIES[0][0]
    total = sum(r[fix][0] for r in rows.values())
    print("%-24s %5s %7s %6s | %6s %6s %6s %6s | %6s %6s | %6s %6s | %6s | %11s %11s %11s" % (
        "motion", "clips", "frames", "share", "MPJPE", "upper", "lower", "hands", "alone", "lower", "IK", "lower",
        "mean", "still fix", "alone", "IK"))
    print("%-24s %5s %7s %6s | %-27s | %-13s | %-13s | %6s | %-35s" % (
        "", "", "", "", "network + leg fix", "network alone", "IK peer", "pose", "still-stance drift/lift worst cm"))
    for what, r in sorted(rows.items(), key=lambda x: x[1][fix][1] / max(1, x[1][fix][0])):
        a, n, k, m = (r[b] for b, _ in BODIES)
        if not a[0]:
            continue
        st = ["%5.1f/%5.1f" % (r["still " + b][1], r["still " + b][2]) for b, _ in STILL]
        print("%-24s %5d %7d %5.1f%% | %6.2f %6.2f %6.2f %6.2f | %6.2f %6.2f | %6.2f %6.2f | %6.2f | %s" % (
            what, a[5], a[0], 100.0 * a[0] / total, a[1] / a[0], a[2] / a[0], a[3] / a[0], a[4] / a[0],
            n[1] / n[0], n[3] / n[0], k[1] / k[0], k[3] / k[0], m[1] / m[0], " ".join(st)))


def main():
    if "--bodies" in sys.argv:
        args = [x for x in sys.argv[1:] if x not in ("--bodies", "--summary")]
        listing = args[1] if len(args) > 1 else "../shared/data/mocap/cmu_motion_listing.csv"
        (summary if "--summary" in sys.argv else lambda f: bodies(f, listing))(args[0])
        return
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
