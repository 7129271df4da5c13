#!/usr/bin/python3
"""Independent DBSCAN for tests/test_jet.c: reads x,y,z lines, prints one label a line.
Usage: dbscan_sklearn.py POINTS.csv EPS MIN_PTS  (Debian's python3-sklearn)"""
import sys

import numpy as np
from sklearn.cluster import DBSCAN

points = np.loadtxt(sys.argv[1], delimiter=",", ndmin=2)
labels = DBSCAN(eps=float(sys.argv[2]), min_samples=int(sys.argv[3])).fit(points).labels_
sys.stdout.write("\n".join(str(int(v)) for v in labels) + "\n")
