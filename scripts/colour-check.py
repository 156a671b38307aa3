#!/usr/bin/env python3
# Checks the five scheme colours, read from src/plot/theme.rs (the one place they
# are set; the page reads them from the module):
# - contrast: each curve against the chart background of the light and the dark
#   theme (also read from theme.rs), the WCAG 2 contrast ratio, at least 3:1
#   (WCAG 1.4.11, non-text contrast);
# - colour vision: each palette simulated under protanopia, deuteranopia and
#   tritanopia (Machado et al. 2009 matrices, severity 1, on linear RGB), then the
#   smallest CIE76 distance in Lab between any two colours (about 10 and more tells
#   lines apart; below 5 they look alike), under each deficiency (and with normal
#   vision) at least the published Okabe-Ito palette's own, which the schemes'
#   colours were darkened or lightened from.
# Prints the palettes before (tab10, Okabe-Ito) and now; exits 1 when a curve is
# under 3:1 or a distance under its floor. Python 3 alone. Run: python3 scripts/colour-check.py
import re
import sys
from pathlib import Path

M = {
 'normal': [[1,0,0],[0,1,0],[0,0,1]],
 'protanopia': [[0.152286,1.052583,-0.204868],[0.114503,0.786281,0.099216],[-0.003882,-0.048116,1.051998]],
 'deuteranopia': [[0.367322,0.860646,-0.227968],[0.280085,0.672501,0.047413],[-0.011820,0.042940,0.968881]],
 'tritanopia': [[1.255528,-0.076749,-0.178779],[-0.078411,0.930809,0.147602],[0.004733,0.691367,0.303900]],
}
OKABE_ITO = ['#0072b2','#d55e00','#009e73','#cc79a7','#e69f00']
CONTRAST = 3.0
def lin(c): c/=255; return c/12.92 if c<=0.04045 else ((c+0.055)/1.055)**2.4
def lab(rgb):
    r,g,b=rgb
    X=0.4124*r+0.3576*g+0.1805*b; Y=0.2126*r+0.7152*g+0.0722*b; Z=0.0193*r+0.1192*g+0.9505*b
    def f(t): return t**(1/3) if t>0.008856 else 7.787*t+16/116
    fx,fy,fz=f(X/0.9505),f(Y),f(Z/1.089)
    return (116*fy-16, 500*(fx-fy), 200*(fy-fz))
def rgb(hexc): return [int(hexc[i:i+2],16) for i in (1,3,5)]
def sim(hexc, m):
    c=[lin(v) for v in rgb(hexc)]
    out=[max(0,min(1,sum(m[r][k]*c[k] for k in range(3)))) for r in range(3)]
    return lab(out)
def dist(a,b): return sum((x-y)**2 for x,y in zip(a,b))**0.5
def luminance(hexc):
    r,g,b=[lin(v) for v in rgb(hexc)]
    return 0.2126*r+0.7152*g+0.0722*b
def contrast(a, b):
    hi,lo=sorted((luminance(a),luminance(b)),reverse=True)
    return (hi+0.05)/(lo+0.05)
def distances(cols):
    out={}
    for kind,m in M.items():
        labs=[sim(c,m) for c in cols]
        out[kind]=min((dist(labs[i],labs[j]),i,j) for i in range(len(cols)) for j in range(i+1,len(cols)))
    return out

theme = (Path(__file__).resolve().parent.parent / 'src/plot/theme.rs').read_text()
hexof = lambda m: '#%02x%02x%02x' % tuple(int(v) for v in m)
schemes = {name.lower(): hexof(c) for name, *c in re.findall(r'Scheme::(\w+) => RGBColor\((\d+), (\d+), (\d+)\)', theme)}
backgrounds = {name.lower(): hexof(c) for name, *c in re.findall(r'pub const (LIGHT|DARK): Theme = Theme \{\s*background: RGBColor\((\d+), (\d+), (\d+)\)', theme)}
if len(schemes) != 5 or set(backgrounds) != {'light', 'dark'}:
    sys.exit(f'colour-check: could not read the five scheme colours and two backgrounds from src/plot/theme.rs ({schemes}, {backgrounds})')

pal = {
 'tab10 (before the schemes took Okabe-Ito)': ['#1f77b4','#d62728','#2ca02c','#9467bd','#ff7f0e'],
 'Okabe-Ito as published (before the contrast check)': OKABE_ITO,
 'the schemes now (' + ', '.join(schemes) + ')': list(schemes.values()),
}
# The smallest distances the schemes' colours may have: Okabe-Ito's own.
FLOOR = {kind: v for kind, (v, _, _) in distances(OKABE_ITO).items()}
failures = []
for k, (name, cols) in enumerate(pal.items()):
    now = k == len(pal) - 1
    d = distances(cols)
    print(name + ': ' + ' '.join(cols))
    print('  colour vision, smallest distance: ' + '; '.join(f'{k} {v:.1f} ({i}-{j})' for k, (v, i, j) in d.items()))
    ratios = '; '.join(f'{theme_name} ' + ' '.join(f'{contrast(c, bg):.2f}' for c in cols) for theme_name, bg in backgrounds.items())
    print(f'  contrast against the chart background: {ratios}')
    if now:
        failures += [f'{kind} distance {v:.2f} below Okabe-Ito\'s {FLOOR[kind]:.2f}' for kind, (v, _, _) in d.items() if v < FLOOR[kind]]
        failures += [f'{scheme} {c} on the {t} background ({bg}): {contrast(c, bg):.2f}:1, under {CONTRAST}:1'
                     for scheme, c in schemes.items() for t, bg in backgrounds.items() if contrast(c, bg) < CONTRAST]
if failures:
    print('colour-check failed:\n  ' + '\n  '.join(failures), file=sys.stderr)
    sys.exit(1)
print(f'ok: every scheme colour at {CONTRAST}:1 or more on both backgrounds; under each colour-vision deficiency no two closer than in Okabe-Ito')
