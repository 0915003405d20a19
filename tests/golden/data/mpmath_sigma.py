# The reference of tests/golden/sigma_roll_off.sh: the singular values of
# C (jωI − A)⁻¹ B + D at 40 digits (mpmath's LU and SVD, no code of portnet's), from the
# model portnet exports, at the frequencies of a CSV (first column Hz, one header line):
#   portnet export netlists/pointing.pn --format m --from d --to theta -o pointing.m
#   portnet sweep netlists/pointing.pn --from d --to theta --freq 0.01:1e6:33 -o f.csv
#   python3 tests/golden/data/mpmath_sigma.py pointing.m f.csv > tests/golden/data/pointing_sigma_mpmath.txt
# (python3-mpmath; 25 s.) Not run by make test: its output is the data file, .txt rather than
# .csv because its 20 digits are mpmath's, not doubles portnet wrote (test_numfmt reads the .csv).
import re, sys, mpmath as mp
mp.mp.dps = 40
src = open(sys.argv[1]).read()
def mat(name):
    m = re.search(r'^%s = \[\n(.*?)\];' % name, src, re.S | re.M)
    return mp.matrix([[mp.mpf(x) for x in r.split()] for r in m.group(1).strip().split('\n')])
A, B, C, D = mat('A'), mat('B'), mat('C'), mat('D')
n = A.rows
print('freq_hz,' + ','.join('sigma_%d' % (i + 1) for i in range(min(B.cols, C.rows))))
for line in open(sys.argv[2]).read().split('\n')[1:]:
    if not line.strip(): continue
    f = line.split(',')[0]
    w = 2 * mp.pi * mp.mpf(f)
    Z = -A
    for i in range(n): Z[i, i] += 1j * w
    X = mp.matrix(n, B.cols)
    for c in range(B.cols):
        x = mp.lu_solve(Z, B.column(c))
        for i in range(n): X[i, c] = x[i]
    sv = sorted((abs(s) for s in mp.svd_c(C * X + D, compute_uv=False)), reverse=True)
    print(f + ',' + ','.join(mp.nstr(s, 20, min_fixed=1, max_fixed=0) for s in sv))
