#!/usr/bin/env python3
"""Markdown table of the segmentation metrics written by scripts/eval-segmentation.sh.

Usage: segmentation_table.py OUT_DIR   (reads OUT_DIR/automatic.json and OUT_DIR/seeded.json)
Per dataset (the ID prefix: t3ds, alsh, iosseg) and over all scans: plain means, missed/extra summed.
"""
import json
import os
import sys

KEYS = [('tooth_iou', 'mean tooth IoU'), ('tooth_iou_all', 'tooth IoU (missed = 0)'), ('id_rate', 'FDI id rate'),
        ('tsa', 'TSA (macro F1)'), ('acc', 'vertex acc'), ('binary_iou', 'tooth/gum IoU'), ('tsa_official', 'TSA official')]


def rows(path):
    per = json.load(open(path))['per_scan']
    groups = {}
    for name, r in per.items():
        groups.setdefault(name.split('-')[0], []).append(r)
    groups['all'] = list(per.values())
    out = []
    for g in sorted(groups, key=lambda k: (k == 'all', k)):
        rs = groups[g]
        vals = ['%.4f' % (sum(r[k] for r in rs) / len(rs)) for k, _ in KEYS]
        out.append((g, len(rs), vals, sum(r['missed'] for r in rs), sum(r['extra'] for r in rs),
                    sum(r['n_gt_teeth'] for r in rs)))
    return out


def main():
    d = sys.argv[1]
    print('| mode | scans | ' + ' | '.join(h for _, h in KEYS) + ' | missed / GT teeth | extra |')
    print('|---|---|' + '---|' * len(KEYS) + '---|---|')
    for mode in ('automatic', 'seeded'):
        p = os.path.join(d, mode + '.json')
        if not os.path.exists(p):
            continue
        for g, n, vals, missed, extra, nt in rows(p):
            label = ('**%s, all**' % mode) if g == 'all' else '%s, %s' % (mode, g)
            print('| %s | %d | %s | %d / %d | %d |' % (label, n, ' | '.join(vals), missed, nt, extra))


if __name__ == '__main__':
    main()
