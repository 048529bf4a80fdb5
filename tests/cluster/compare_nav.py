#!/usr/bin/env python3
"""Largest position difference between two nav_corrected.csv files; fails above a bound.
usage: compare_nav.py A.csv B.csv [bound_m (0.01)]"""
import csv
import math
import sys


def read(path):
    with open(path, newline="") as f:
        return [(float(r["time"]), float(r["x"]), float(r["y"]), float(r["depth"]))
                for r in csv.DictReader(f)]


a, b = read(sys.argv[1]), read(sys.argv[2])
bound = float(sys.argv[3]) if len(sys.argv) > 3 else 0.01
if len(a) != len(b) or not a:
    sys.exit(f"compare_nav: {len(a)} and {len(b)} samples")
worst = max(math.dist(p[1:], q[1:]) for p, q in zip(a, b))
print(f"compare_nav: {len(a)} samples, largest position difference {worst:.4f} m (bound {bound} m)")
sys.exit(0 if worst <= bound else 1)
