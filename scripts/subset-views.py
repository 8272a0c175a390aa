#!/usr/bin/env python3
"""A graspsim dataset with some of its views left out, by camera height, for training studies.

The subset links to the source's image and label files and writes its own index.json with the
views it keeps. Used by the label study in session 32 (README, "Framing"):

  scripts/subset-views.py data/labels/verified/single-seen data/labels-e2/verified/single-seen --min-height 0.195
      (the views the d435 sees: the 122 blank ones below its 0.195 m minimum range left out)
  scripts/subset-views.py data/labels-s31/verified/single-seen data/labels-e1/verified/single-seen --drop-height 0.225
      (the views raised to 0.225 m left out)

then link the test sets in (DATA/LABELS/single-unseen) and run scripts/reproduce-labels.sh with
DATA set to the subset's root.
"""
import argparse
import json
import os
import sys


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("src")
    p.add_argument("dst")
    p.add_argument("--min-height", type=float, help="keep views whose camera is at least this high (m)")
    p.add_argument("--drop-height", type=float, help="leave out views whose camera is at this height (m, within 0.1 mm)")
    a = p.parse_args()
    index_path = os.path.join(a.src, "index.json")
    try:
        with open(index_path) as f:
            index = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"{index_path}: {e}")
    if os.path.exists(a.dst) and os.listdir(a.dst):
        sys.exit(f"{a.dst}: exists and is not empty")

    def keep(image):
        h = image["camera_height"]
        if a.min_height is not None and h < a.min_height:
            return False
        if a.drop_height is not None and abs(h - a.drop_height) < 1e-4:
            return False
        return True

    total = len(index["images"])
    kept = [im for im in index["images"] if keep(im)]
    os.makedirs(a.dst, exist_ok=True)
    for im in kept:
        for suffix in ("d.tiff", "cpos.txt", "r.png"):
            path = os.path.abspath(os.path.join(a.src, im["id"] + suffix))
            if os.path.exists(path):
                os.symlink(path, os.path.join(a.dst, im["id"] + suffix))
    index["images"] = kept
    with open(os.path.join(a.dst, "index.json"), "w") as f:
        json.dump(index, f)
    print(f"kept {len(kept)} views, left out {total - len(kept)}")


if __name__ == "__main__":
    main()
