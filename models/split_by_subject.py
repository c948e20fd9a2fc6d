#!/usr/bin/env python3
"""Marks the clips of a direct-mode mocap dataset made by `intentbody synth` by CMU subject:
clips of the held-out subjects get group "heldout", the others "creator" (the group that trains);
spliced clips (pieces of two random takes, possibly of a held-out subject) are dropped, and so
are arm swaps (`synth --arm-swaps`: one take's body with another's arms) unless both takes are of
training subjects, so no held-out subject's motion reaches training. Rewrites DIR/dataset.json in
place.

usage: models/split_by_subject.py DIR [--heldout 5,13]
"""
import argparse
import collections
import json
import re


SUBJECT = r"cmu_(?:cc3_|amc2bvh_)?(\d+)_"


def subject(name):
    m = re.search(SUBJECT, name)
    return int(m.group(1)) if m else None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--heldout", default="5,13")
    a = ap.parse_args()
    held = {int(s) for s in a.heldout.split(",")}
    path = a.dir + "/dataset.json"
    d = json.load(open(path))
    kept, count = [], collections.Counter()
    for e in d["clips"]:
        if "splice" in e["name"]:
            continue
        if "armswap_" in e["name"]:
            if held & {int(s) for s in re.findall(SUBJECT, e["name"])}:
                continue
            e["group"] = "creator"
            count["creator (arm swaps)"] += 1
            kept.append(e)
            continue
        s = subject(e["name"])
        e["group"] = "heldout" if s in held else "creator"
        count[e["group"]] += 1
        kept.append(e)
    d["clips"] = kept
    json.dump(d, open(path, "w"), indent=1)
    print("%s: %d clips, %s; held-out subjects %s" % (path, len(kept), dict(count), sorted(held)))


if __name__ == "__main__":
    main()
