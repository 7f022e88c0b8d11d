#!/usr/bin/python3
"""Compares two output trees (scripts/reference_outputs.sh) byte for byte, timings aside: every
file under OLD must exist under NEW with the same bytes, except that frames.csv, estimates.csv and
summary.csv are compared without their timing columns (t_fe_ms, t_match_ms, t_lm_ms), summary.md
without Table 2 and the acquisition times (timings), and scene.json without git_commit and command_line (and with the
trees' own paths, which name the inputs of estimate and run, made equal). Exit 1 when a file
differs, is missing or is extra.

    /usr/bin/python3 scripts/compare_outputs.py OLD NEW
"""
import sys, os, re, csv, io
A, B = sys.argv[1], sys.argv[2]
TIMING = {'t_fe_ms', 't_match_ms', 't_lm_ms', 't_acq_ms', 't_acq_median_ms', 't_acq_p99_ms'}
def strip_csv(text):
    rows = list(csv.reader(io.StringIO(text)))
    if not rows: return rows
    keep = [i for i, h in enumerate(rows[0]) if h not in TIMING]
    return [[r[i] for i in keep if i < len(r)] for r in rows]
bad = 0; n = 0
for root, _, files in os.walk(A):
    for f in files:
        pa = os.path.join(root, f); rel = os.path.relpath(pa, A); pb = os.path.join(B, rel)
        n += 1
        if not os.path.exists(pb): print('MISSING', rel); bad += 1; continue
        da, db = open(pa, 'rb').read(), open(pb, 'rb').read()
        if da == db: continue
        if f in ('frames.csv', 'estimates.csv', 'summary.csv'):
            if strip_csv(da.decode()) == strip_csv(db.decode()): continue
        if f == 'summary.md':
            # Table 2 is timings, and so are the Acquisition table's last two columns (t_acq).
            def t(x):
                x = re.sub(r'## Table 2.*?## Table 3', '', x.decode(), flags=re.S)
                head, sep, acq = x.partition('## Acquisition')
                rest = ''
                if sep and '\n## ' in acq:
                    acq, rest = acq.split('\n## ', 1)
                    rest = '\n## ' + rest
                acq = re.sub(r'\| [^|]* \| [^|]* \|$', '|', acq, flags=re.M)
                return head + sep + acq + rest
            if t(da) == t(db): continue
        if f == 'scene.json':
            # The inputs of estimate and run lie in the tree itself: its root is a placeholder.
            def j(x, root):
                t = x.decode().replace(os.path.abspath(root), 'ROOT').replace(root, 'ROOT')
                return re.sub(r'"(git_commit|command_line)": "[^"]*"', '', t)
            if j(da, A) == j(db, B): continue
        print('DIFF', rel); bad += 1
for root, _, files in os.walk(B):
    for f in files:
        rel = os.path.relpath(os.path.join(root, f), B)
        if not os.path.exists(os.path.join(A, rel)): print('EXTRA', rel); bad += 1
print(f'{n} files compared, {bad} differ')
sys.exit(1 if bad else 0)
