# usage: python3 tests/tools/cell_table.py RVE_HELP.txt FE2_HELP.txt  (from `rve --help`, `fe2 --help`)
# The cell's entries: rve subsection, fe2 subsection, unit, range, defaults,
# generated from `rve --help` and `fe2 --help` (the Ranges part: pattern and
# documentation; the Defaults part: the default values).
import re, sys
def parse(path):
    lines = open(path).read().split('\n')
    defaults, ranges = {}, {}
    sec = None; part = 0
    for i, l in enumerate(lines):
        if l.startswith('# Listing of Parameters'): part = 1
        m = re.match(r'^subsection (.*)$', l)
        if m: sec = m.group(1)
        if part == 1:
            m = re.match(r'^  set (.+?)\s+= ?(.*)$', l)
            if m and sec and ' =   ' not in l: defaults.setdefault((sec, m.group(1).strip()), m.group(2).split(' # ')[0].strip())
        m = re.match(r'^  set (.+?)\s+=   (.*)$', l)
        if m and sec:
            doc = lines[i+1].strip()
            ranges[(sec, m.group(1).strip())] = (m.group(2).strip(), doc[1:-1] if doc.startswith('(') else '')
    return defaults, ranges
rd, rr = parse(sys.argv[1]); fd, fr = parse(sys.argv[2])
rsec = {'Packing', 'Material', 'Cell', 'Control'}; fsec = {'Micro', 'Coupling'}
rn = {n: s for (s, n) in rr if s in rsec}; fn = {n: s for (s, n) in fr if s in fsec}
def rng(p):
    p = p.replace('A floating point number v such that ', '').replace('An integer n such that ', '')
    p = p.replace(' <= MAX_DOUBLE', '').replace(' <= 2147483647', '').replace('Any one of ', '')
    return p.replace('|', '\\|')
print('| entry | rve | fe2 | unit | range (rve / fe2 where it differs) | default rve | default fe2 | same documentation |')
print('|---|---|---|---|---|---|---|---|')
for n in sorted(set(rn) & set(fn)):
    rp, rdoc = rr[(rn[n], n)]; fp, fdoc = fr[(fn[n], n)]
    units = re.findall(r'\[[^\]]*\]', rdoc)
    unit = units[-1] if units else '-'
    r = rng(rp) + ('' if rp == fp else ' / ' + rng(fp))
    dr = rd.get((rn[n], n), '?') or '(empty)'; df = fd.get((fn[n], n), '?') or '(empty)'
    print(f'| `{n}` | `{rn[n]}` | `{fn[n]}` | {unit} | {r} | {dr} | {df} | {"yes" if rdoc == fdoc else "no"} |')
