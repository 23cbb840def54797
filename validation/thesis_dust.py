#!/usr/bin/python3
"""Thesis section 4.5: what the thesis saw in the dust and could not explain.

Runs the 25 ten-species cases (Tables 4.1/4.2) as the sweep
cases/thesis/batch.yaml, three ways:
  thesis_desc  the thesis' pressure form, species largest first (as the thesis
               numbers them and as the case files list them: the dust, s10, is
               the species not evolved, phi_10 = 1 - sum)
  total_desc   the total form (order-independent, model.md section 3)
  thesis_asc   the thesis' pressure form with the sizes listed smallest first
               (the dust evolved; s9, the next-smallest, taken as 1 - sum)
and reads, for the dust (s10, size 1, in every variant), what the sweep's
scene observes (batch_base.yaml's observe: list) from sweep.csv, whose
columns hold each observable's reductions:
  base0, base_end  dust fraction in the lowest cell at t = 0 and t = 2.4
  base_min, _max   its extremes over t (an overshoot or a first move the
                   wrong way shows as an extreme beyond base_end or base0)
  top_end          dust fraction in the highest cell at t = 2.4
  t90              settling time (dust_base.t90): the first output time after
                   which the base value stays within 10 % of |base_end - base0|
                   of base_end
  turns            reversals of the base value in time (from the observed
                   series, observables.csv): a turn is counted when the value
                   moves back from its running extreme by more than 1e-3 (so
                   round-off and sub-1e-3 wiggles are not counted)
  top_minus_base   top_end - base_end
Writes validation/out/thesis_dust/{dust.csv, RESULT.md, dust_base.png,
dust_top_minus_base.png, fig4_8bc.png}. Needs build/segcrush and Debian's
python3-matplotlib (scripts/install-deps). Uses only the standard library
besides matplotlib. Three sweeps of 25 runs at -j 2.

  /usr/bin/python3 validation/thesis_dust.py [--reuse]
"""
import csv
import os
import re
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


def ascending_sweep():
    """batch.yaml with every distribution listed smallest first (the dust, s10,
    evolved; s9 taken as 1 - sum in the thesis form), the names kept with
    their sizes, so that the observables still watch the same classes."""
    src = os.path.join(ROOT, 'cases', 'thesis', 'batch.yaml')
    out = []
    for line in open(src):
        m = re.match(r'(\s*- \{sizes: \[)([^\]]*)(\], law: .*)$', line.rstrip('\n'))
        if m:
            sz = [x.strip() for x in m.group(2).split(',')]
            names = ['s%d' % (len(sz) - k) for k in range(len(sz))]
            line = '%s%s], names: [%s%s\n' % (m.group(1), ', '.join(reversed(sz)), ', '.join(names), m.group(3))
        elif line.startswith('scene:'):
            line = 'scene: %s\n' % os.path.join(ROOT, 'cases', 'thesis', 'batch_base.yaml')
        out.append(line)
    path = os.path.join(OUT, 'batch_ascending.yaml')
    with open(path, 'w') as f:
        f.writelines(out)
    return path


def sweep(variant, reuse):
    """The 25 cases as one sweep (cases/thesis/batch.yaml) in one variant; its directory."""
    d = os.path.join(OUT, 'sweeps', variant)
    if reuse and os.path.exists(os.path.join(d, 'sweep.csv')):
        return d
    src = ascending_sweep() if variant == 'thesis_asc' else os.path.join(ROOT, 'cases', 'thesis', 'batch.yaml')
    pressure = 'total' if variant == 'total_desc' else 'thesis'
    subprocess.run([SEG, 'sweep', src, '--quiet', '--out', d, '-j', '2', '--set', 'flux.pressure=' + pressure],
                   check=True)
    return d


def members(d):
    """sweep.csv's rows by (distribution, setting): the observables the
    scene asks for (dust_base, dust_top, coarse_height) already reduced"""
    with open(os.path.join(d, 'sweep.csv')) as f:
        return {(r['species'], r['params']): r for r in csv.DictReader(f)}


def dust_base_series(d, row):
    """the dust at the base over time, as the run observed it (observables.csv)"""
    with open(os.path.join(d, row['dir'], 'observables.csv')) as f:
        r = csv.DictReader(f)
        rows = [(float(x['t']), float(x['dust_base']), float(x['dust_top'])) for x in r]
    return [t for t, _, _ in rows], [b for _, b, _ in rows], [u for _, _, u in rows]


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


def main():
    reuse = '--reuse' in sys.argv
    os.makedirs(OUT, exist_ok=True)
    rows, series, profiles = [], {}, {}
    for v in VARIANTS:
        d = sweep(v, reuse)
        table = members(d)
        print('thesis_dust: %s: 25 runs done' % v, flush=True)
        for dist in DISTS:
            for st in SETTINGS:
                m = table[(dist, st)]
                assert m['status'] == 'completed', (v, dist, st, m['reason'])
                times, base, top = dust_base_series(d, m)
                series[(dist, st, v)] = (times, base, top)
                profiles[(dist, st, v)] = (None, None, os.path.join(d, m['dir']))
                rows.append(dict(distribution=dist, case=LETTER[st], D=st.split('_')[0][1:],
                                 P0=st.split('_')[1][1:], variant=v,
                                 base0='%.4f' % base[0], base_min='%.4f' % float(m['dust_base.min']),
                                 base_max='%.4f' % float(m['dust_base.max']),
                                 base_end='%.4f' % float(m['dust_base']), top_end='%.4f' % float(m['dust_top']),
                                 t90='%.2f' % float(m['dust_base.t90']), turns=turns(base, TURN_TOL),
                                 top_minus_base='%+.4f' % (float(m['dust_top']) - float(m['dust_base']))))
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
