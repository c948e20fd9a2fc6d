#!/usr/bin/env python3
"""Marks the clips of a direct-mode mocap dataset made by `intentbody synth` by CMU subject or
HDM05 actor: clips of the held-out subjects get group "heldout", the others "creator" (the group
that trains). --heldout takes CMU subject numbers and HDM05 actor names (bd, bk, dg, mm, tr; the
actor of hdm05_asfamc_mm_HDM_mm_squat3Reps_011_120_s0 is mm), mixed as wanted: `--heldout mm,tr`
is HDM05's own test split, `--heldout 8,14` a CMU fold (HDM05 clips then train);
spliced clips (pieces of two random takes, possibly of a held-out subject) are dropped, and so
are arm swaps (`synth --arm-swaps`: one take's body with another's arms) unless both takes are of
training subjects, so no held-out subject's motion reaches training. Rewrites DIR/dataset.json in
place. With --train-fraction F only that fraction of the training subjects is kept (the first of
them in a fixed shuffled order, so a smaller fraction is a subset of a larger one); the others'
clips are dropped: the learning curve of docs/results.md, section 2. With --operators (a seated
dataset made with several operators) a clip is also kept only when its operator fits its side:
creators (C1..C3) express the training subjects' motions and the built-in ones, every other
operator (H, W, S) the held-out subjects' motions, so neither the person nor the operator of a
held-out clip is seen in training. An empty --heldout keeps every subject on the training side
(a model to ship). With --builtin-copies N every training clip of a built-in class is listed N
times (copies named NAME_copy2, ...: the same files), so that a model fine-tuned on real motion
keeps rehearsing the classes it started from (docs/training.md, "Fine-tuning").

usage: models/split_by_subject.py DIR [--heldout 5,13] [--train-fraction 0.5] [--operators]
                                  [--builtin-copies N]
"""
import argparse
import collections
import json
import math
import random
import re


SUBJECT = r"cmu_(?:cc3_|amc2bvh_)?(\d+)_"
ACTOR = r"hdm05_(?:asfamc_|amc2bvh_)([a-z]{2})_"  # hdm05_asfamc_mm_HDM_mm_..., hdm05_amc2bvh_bd_HDM_bd_...


def subject(name):
    """The CMU subject (an int) or the HDM05 actor (a str) of a clip, None for neither."""
    m = re.search(SUBJECT, name)
    if m:
        return int(m.group(1))
    m = re.search(ACTOR, name)
    return m.group(1) if m else None


def subjects(name):
    """Every CMU subject and HDM05 actor named in a clip's name (both takes of an arm swap)."""
    return {int(s) for s in re.findall(SUBJECT, name)} | set(re.findall(ACTOR, name))


def held_subject(s):
    if s.isdigit():
        return int(s)
    if re.fullmatch(r"[a-z]{2}", s):
        return s
    raise ValueError(s)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--heldout", default="5,13")
    ap.add_argument("--train-fraction", type=float, default=1.0)
    ap.add_argument("--operators", action="store_true")
    ap.add_argument("--builtin-copies", type=int, default=1)
    a = ap.parse_args()
    if a.builtin_copies < 1:
        ap.error("--builtin-copies is %d, expected a whole number of at least 1" % a.builtin_copies)
    if not 0 < a.train_fraction <= 1:
        ap.error("--train-fraction is %g, expected a number in (0, 1]" % a.train_fraction)
    try:
        held = {held_subject(s) for s in a.heldout.split(",")} if a.heldout else set()
    except ValueError as e:
        ap.error("--heldout has '%s', expected CMU subject numbers or HDM05 actor names (bd, bk, dg, mm, tr)"
                 % e)
    path = a.dir + "/dataset.json"
    d = json.load(open(path))
    every = {subject(e["name"]) for e in d["clips"]} - held - {None}
    dropped = set()
    for kind in (int, str):  # CMU subjects, then HDM05 actors: each source's fraction on its own
        training = sorted(s for s in every if isinstance(s, kind))
        random.Random(0).shuffle(training)
        dropped |= set(training[math.ceil(a.train_fraction * len(training)):])
    kept, count = [], collections.Counter()
    for e in d["clips"]:
        if "splice" in e["name"]:
            continue
        if "armswap_" in e["name"]:
            if (held | dropped) & subjects(e["name"]):
                continue
            if a.operators and not e["operator"].startswith("C"):
                continue
            e["group"] = "creator"
            count["creator (arm swaps)"] += 1
            kept.append(e)
            continue
        s = subject(e["name"])
        if s in dropped:
            continue
        e["group"] = "heldout" if s in held else "creator"
        if a.operators and (e["group"] == "creator") != e["operator"].startswith("C"):
            continue
        count[e["group"]] += 1
        kept.append(e)
        if e["group"] == "creator" and s is None and "_builtin_" in e["name"]:
            for k in range(2, a.builtin_copies + 1):
                kept.append(dict(e, name="%s_copy%d" % (e["name"], k)))
                count["creator (built-in copies)"] += 1
    d["clips"] = kept
    json.dump(d, open(path, "w"), indent=1)
    print("%s: %d clips, %s; held-out subjects %s%s" % (path, len(kept), dict(count), ordered(held),
                                                       "; dropped subjects %s" % ordered(dropped) if dropped else ""))


def ordered(subjects):
    """CMU subjects in order, then HDM05 actors (sorted() alone cannot compare an int with a str)."""
    return sorted(s for s in subjects if isinstance(s, int)) + sorted(s for s in subjects if isinstance(s, str))


if __name__ == "__main__":
    main()
