#!/usr/bin/python3
"""Thesis section 4.5: what the thesis saw in the dust and could not explain.

Runs the 25 ten-species cases of cases/thesis/ (Tables 4.1/4.2) three ways:
  thesis_desc  the thesis' pressure form, species largest first (as the thesis
               numbers them and as the case files list them: the dust, s10, is
               the species not evolved, phi_10 = 1 - sum)
  total_desc   the total form (order-independent, model.md section 3)
  thesis_asc   the thesis' pressure form with the sizes listed smallest first
               (the dust evolved; s9, the next-smallest, taken as 1 - sum)
and measures, for the dust (s10, size 1, in every variant):
  base0, base_end  dust fraction in the lowest cell at t = 0 and t = 2.4
  base_min, _max   its extremes over t (an overshoot or a first move the
                   wrong way shows as an extreme beyond base_end or base0)
  top_end          dust fraction in the highest cell at t = 2.4
  t90              settling time: the first output time after which the base
                   value stays within 10 % of |base_end - base0| of base_end
  turns            reversals of the base value in time: a turn is counted when
                   the value moves back from its running extreme by more than
                   1e-3 (so round-off and sub-1e-3 wiggles are not counted)
  top_minus_base   top_end - base_end
Writes validation/out/thesis_dust/{dust.csv, RESULT.md, dust_base.png,
dust_top_minus_base.png, fig4_8bc.png}. Needs build/segcrush and Debian's
python3-matplotlib (scripts/install-deps). Uses only the standard library
besides matplotlib. About 75 runs of 2-3 s each.

  /usr/bin/python3 validation/thesis_dust.py [--reuse]
"""
import csv
import glob
import os
import subprocess
import sys

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), '..'))
SEG = os.path.join(ROOT, 'build', 'segcrush')
OUT = os.path.join(ROOT, 'validation', 'out', 'thesis_dust')
DUST = 's10'
TURN_TOL = 1e-3
DISTS = ['small_rich', 'large_rich', 'peak', 'broad', 'realistic']
SETTINGS = ['D0.1_P0.1', 'D0.1_P0.2', 'D0.1_P0.5', 'D0.2_P0.1', 'D0.5_P0.1']
LETTER = dict(zip(SETTINGS, 'abcde'))
# what the thesis says in section 4.5 about each distribution's dust
THESIS = {
    'small_rich': 'packeted: dust settles at the base, stable after about 0.5-0.7',
    'large_rich': 'packeted: dust settles at the base, stable after about 0.5-0.7',
    'peak': "dust has a 'much more fluctuating outline', stabilising eventually",
    'broad': "dust 'migrating and accumulating near top boundary'",
    'realistic': "'similar fluctuation for dust population'",
}
VARIANTS = ['thesis_desc', 'total_desc', 'thesis_asc']


def sizes_of(path):
    for line in open(path):
        s = line.strip()
        if s.startswith('sizes:'):
            return [x.strip() for x in s.split('[', 1)[1].rsplit(']', 1)[0].split(',')]
    raise SystemExit('%s: no species.sizes line' % path)


def run(case, variant, reuse):
    d = os.path.join(OUT, 'runs', variant, os.path.basename(case)[:-5])
    if reuse and os.path.exists(os.path.join(d, 'column.csv')):
        return d
    args = [SEG, 'run', case, '--quiet', '--out', d]
    if variant == 'total_desc':
        args += ['--set', 'flux.pressure=total']
    else:
        args += ['--set', 'flux.pressure=thesis']
    if variant == 'thesis_asc':
        sz = sizes_of(case)
        names = ['s%d' % (len(sz) - k) for k in range(len(sz))]
        args += ['--set', 'species.sizes=[%s]' % ', '.join(reversed(sz)),
                 '--set', 'species.names=[%s]' % ', '.join(names)]
    subprocess.run(args, check=True)
    return d


def read_dust(d):
    """Times, dust at the base, dust at the top, and the terminal profile."""
    with open(os.path.join(d, 'column.csv')) as f:
        r = csv.reader(f)
        head = next(r)
        k = head.index(DUST)
        rows = [(float(x[0]), float(x[1]), float(x[k])) for x in r]
    times = sorted(set(t for t, _, _ in rows))
    zs = sorted(set(z for _, z, _ in rows))
    by = {(t, z): v for t, z, v in rows}
    base = [by[(t, zs[0])] for t in times]
    top = [by[(t, zs[-1])] for t in times]
    prof = [by[(times[-1], z)] for z in zs]
    return times, base, top, zs, prof


def turns(x, tol):
    """Reversals with hysteresis tol: a turn is a move back from the running extreme by more than tol."""
    n, direction, ext = 0, 0, x[0]
    for v in x[1:]:
        if direction == 0:
            if abs(v - x[0]) > tol:
                direction, ext = (1 if v > x[0] else -1), v
        elif direction * (v - ext) > 0:
            ext = v
        elif direction * (ext - v) > tol:
            n, direction, ext = n + 1, -direction, v
    return n


def t90(times, x):
    band = 0.1 * abs(x[-1] - x[0])
    last_out = None
    for i, v in enumerate(x):
        if abs(v - x[-1]) > band:
            last_out = i
    return times[0] if last_out is None else times[min(last_out + 1, len(x) - 1)]


def main():
    reuse = '--reuse' in sys.argv
    os.makedirs(OUT, exist_ok=True)
    rows, series, profiles = [], {}, {}
    for dist in DISTS:
        for st in SETTINGS:
            case = os.path.join(ROOT, 'cases', 'thesis', 'ten_%s_%s.yaml' % (dist, st))
            for v in VARIANTS:
                d = run(case, v, reuse)
                times, base, top, zs, prof = read_dust(d)
                series[(dist, st, v)] = (times, base, top)
                profiles[(dist, st, v)] = (zs, prof, d)
                rows.append(dict(distribution=dist, case=LETTER[st], D=st.split('_')[0][1:],
                                 P0=st.split('_')[1][1:], variant=v,
                                 base0='%.4f' % base[0], base_min='%.4f' % min(base), base_max='%.4f' % max(base),
                                 base_end='%.4f' % base[-1], top_end='%.4f' % top[-1],
                                 t90='%.2f' % t90(times, base), turns=turns(base, TURN_TOL),
                                 top_minus_base='%+.4f' % (top[-1] - base[-1])))
            print('thesis_dust: %s %s done' % (dist, st), flush=True)
    with open(os.path.join(OUT, 'dust.csv'), 'w', newline='') as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    write_md(rows)
    draw(series, profiles)
    print(open(os.path.join(OUT, 'RESULT.md')).read())


def write_md(rows):
    get = {(r['distribution'], r['case'], r['variant']): r for r in rows}
    with open(os.path.join(OUT, 'RESULT.md'), 'w') as f:
        f.write('# Thesis section 4.5: the dust (s10, size 1) in the 25 ten-species cases\n\n')
        f.write('Base = lowest cell (z = 0.025), top = highest (z = 0.975), nz 20, t in [0, 2.4]; '
                'start 0.1 everywhere. t90: settling time of the base value to within 10 %% of its change; '
                'turns: reversals of the base value larger than %g. Variants: thesis form, largest first '
                '(as the thesis); total form; thesis form, smallest first.\n\n' % TURN_TOL)
        f.write('| distribution | case (D, P0) | the thesis says | base end: thesis / total / thesis asc | '
                'top end: thesis / total / thesis asc | t90 | turns | top - base |\n')
        f.write('|---|---|---|---|---|---|---|---|\n')
        for dist in DISTS:
            for st in SETTINGS:
                c = LETTER[st]
                rs = [get[(dist, c, v)] for v in VARIANTS]
                f.write('| %s | (%s) %s, %s | %s | %s | %s | %s | %s | %s |\n' % (
                    dist, c, rs[0]['D'], rs[0]['P0'], THESIS[dist] if c == 'a' else '',
                    ' / '.join(r['base_end'] for r in rs), ' / '.join(r['top_end'] for r in rs),
                    ' / '.join(r['t90'] for r in rs), ' / '.join(str(r['turns']) for r in rs),
                    ' / '.join(r['top_minus_base'] for r in rs)))
        f.write('\nEvery column with three entries reads thesis form largest first / total form / '
                'thesis form smallest first. All numbers: dust.csv.\n')


def draw(series, profiles):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    # Okabe-Ito colours with distinct line styles and markers (grey-safe)
    cols = ['#000000', '#E69F00', '#56B4E9', '#009E73', '#0072B2', '#D55E00', '#CC79A7']
    styles = ['-', '--', '-.', ':', (0, (5, 1, 1, 1, 1, 1))]
    marks = ['o', 's', '^', 'v', 'D']
    fig, axes = plt.subplots(3, 5, figsize=(16, 9), sharex=True, sharey=True)
    for j, v in enumerate(VARIANTS):
        for i, dist in enumerate(DISTS):
            ax = axes[j][i]
            for k, st in enumerate(SETTINGS):
                t, base, _ = series[(dist, st, v)]
                ax.plot(t, base, color=cols[k], ls=styles[k], marker=marks[k], markevery=30, ms=4,
                        label='(%s) D %s, P0 %s' % (LETTER[st], st.split('_')[0][1:], st.split('_')[1][1:]))
            ax.axhline(0.1, color='0.6', lw=0.8)
            ax.grid(alpha=0.3)
            if j == 0:
                ax.set_title(dist.replace('_', ' '))
            if i == 0:
                ax.set_ylabel('%s\ndust at the base' % {'thesis_desc': 'thesis form,\nlargest first',
                                                         'total_desc': 'total form',
                                                         'thesis_asc': 'thesis form,\nsmallest first'}[v])
            if j == 2:
                ax.set_xlabel('t')
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc='lower center', ncol=5, frameon=False)
    fig.suptitle('Dust (size 1, s10) in the lowest cell over time: the 25 ten-species cases (thesis 4.5)')
    fig.tight_layout(rect=(0, 0.05, 1, 0.97))
    fig.savefig(os.path.join(OUT, 'dust_base.png'), dpi=90)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(14, 5))
    hatches = ['', '//', '..']
    w = 0.27
    xs = list(range(25))
    for j, v in enumerate(VARIANTS):
        vals = [series[(dist, st, v)][2][-1] - series[(dist, st, v)][1][-1] for dist in DISTS for st in SETTINGS]
        ax.bar([x + (j - 1) * w for x in xs], vals, w, color=cols[[4, 1, 3][j]], hatch=hatches[j],
               edgecolor='black', lw=0.5,
               label={'thesis_desc': 'thesis form, largest first (as the thesis)', 'total_desc': 'total form',
                      'thesis_asc': 'thesis form, smallest first'}[v])
    ax.axhline(0, color='black', lw=0.8)
    ax.set_xticks(xs)
    ax.set_xticklabels(['%s (%s)' % (dist.replace('_', ' '), LETTER[st]) for dist in DISTS for st in SETTINGS],
                       rotation=60, ha='right')
    ax.set_ylabel('dust at the top - at the base, t = 2.4')
    ax.set_title('Terminal top-minus-base dust fraction, 25 cases x 3 variants: negative = dust at the base')
    ax.legend(loc='upper left', bbox_to_anchor=(1.01, 1), frameon=False)
    ax.grid(axis='y', alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, 'dust_top_minus_base.png'), dpi=90)
    plt.close(fig)

    # Fig. 4.8 (b), (c): terminal phi_1 and phi_10 of small grain rich across the five settings
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.8), sharey=True)
    for a, sp in enumerate(['s1', 's10']):
        ax = axes[a]
        for k, st in enumerate(SETTINGS):
            d = profiles[('small_rich', st, 'thesis_desc')][2]
            with open(os.path.join(d, 'column.csv')) as f:
                r = csv.reader(f)
                head = next(r)
                c = head.index(sp)
                data = [(float(x[0]), float(x[1]), float(x[c])) for x in r]
            tend = max(t for t, _, _ in data)
            zp = [(z, v) for t, z, v in data if t == tend]
            ax.plot([v for _, v in zp], [z for z, _ in zp], color=cols[k], ls=styles[k], marker=marks[k], ms=4,
                    label='(%s) D %s, P0 %s' % (LETTER[st], st.split('_')[0][1:], st.split('_')[1][1:]))
        ax.axvline(0.1, color='0.5', ls=':', lw=1, label='start, 0.1')
        ax.set_xlabel('phi at t = 2.4')
        ax.set_title('(%s) %s (%s)' % ('bc'[a], 'phi_1, the largest (d 1.6)' if a == 0 else 'phi_10, the dust (d 1)', sp))
        ax.grid(alpha=0.3)
    axes[0].set_ylabel('z')
    axes[1].legend(loc='upper left', bbox_to_anchor=(1.02, 1), frameon=False)
    fig.suptitle('Thesis Fig. 4.8 (b), (c): small grain rich, thesis pressure form, largest first')
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, 'fig4_8bc.png'), dpi=90)
    plt.close(fig)


if __name__ == '__main__':
    main()
