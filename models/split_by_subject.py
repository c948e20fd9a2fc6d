#!/usr/bin/env python3
"""Marks the clips of a direct-mode mocap dataset made by `intentbody synth` by CMU subject:
clips of the held-out subjects get group "heldout", the others "creator" (the group that trains);
spliced clips (pieces of two random takes, possibly of a held-out subject) are dropped, and so
are arm swaps (`synth --arm-swaps`: one take's body with another's arms) unless both takes are of
training subjects, so no held-out subject's motion reaches training. Rewrites DIR/dataset.json in
place. With --train-fraction F only that fraction of the training subjects is kept (the first of
them in a fixed shuffled order, so a smaller fraction is a subset of a larger one); the others'
clips are dropped: the learning curve of docs/results.md, section 2.

usage: models/split_by_subject.py DIR [--heldout 5,13] [--train-fraction 0.5]
"""
import argparse
import collections
import json
import math
import random
import re


SUBJECT = r"cmu_(?:cc3_|amc2bvh_)?(\d+)_"


def subject(name):
    m = re.search(SUBJECT, name)
    return int(m.group(1)) if m else None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--heldout", default="5,13")
    ap.add_argument("--train-fraction", type=float, default=1.0)
    a = ap.parse_args()
    if not 0 < a.train_fraction <= 1:
        ap.error("--train-fraction is %g, expected a number in (0, 1]" % a.train_fraction)
    held = {int(s) for s in a.heldout.split(",")}
    path = a.dir + "/dataset.json"
    d = json.load(open(path))
    training = sorted({subject(e["name"]) for e in d["clips"]} - held - {None})
    random.Random(0).shuffle(training)
    dropped = set(training[math.ceil(a.train_fraction * len(training)):])
    kept, count = [], collections.Counter()
    for e in d["clips"]:
        if "splice" in e["name"]:
            continue
        if "armswap_" in e["name"]:
            if (held | dropped) & {int(s) for s in re.findall(SUBJECT, e["name"])}:
                continue
            e["group"] = "creator"
            count["creator (arm swaps)"] += 1
            kept.append(e)
            continue
        s = subject(e["name"])
        if s in dropped:
            continue
        e["group"] = "heldout" if s in held else "creator"
        count[e["group"]] += 1
        kept.append(e)
    d["clips"] = kept
    json.dump(d, open(path, "w"), indent=1)
    print("%s: %d clips, %s; held-out subjects %s%s" % (path, len(kept), dict(count), sorted(held),
                                                       "; dropped subjects %s" % sorted(dropped) if dropped else ""))


if __name__ == "__main__":
    main()
