#!/usr/bin/env python3
# Colour-vision check of the five scheme colours: each palette simulated under
# protanopia, deuteranopia and tritanopia (Machado et al. 2009 matrices, severity 1,
# on linear RGB), then the smallest CIE76 distance in Lab between any two colours
# (about 10 and more tells lines apart; below 5 they look alike). Run: python3 scripts/colour-check.py
M = {
 'normal': [[1,0,0],[0,1,0],[0,0,1]],
 'protanopia': [[0.152286,1.052583,-0.204868],[0.114503,0.786281,0.099216],[-0.003882,-0.048116,1.051998]],
 'deuteranopia': [[0.367322,0.860646,-0.227968],[0.280085,0.672501,0.047413],[-0.011820,0.042940,0.968881]],
 'tritanopia': [[1.255528,-0.076749,-0.178779],[-0.078411,0.930809,0.147602],[0.004733,0.691367,0.303900]],
}
def lin(c): c/=255; return c/12.92 if c<=0.04045 else ((c+0.055)/1.055)**2.4
def lab(rgb):
    r,g,b=rgb
    X=0.4124*r+0.3576*g+0.1805*b; Y=0.2126*r+0.7152*g+0.0722*b; Z=0.0193*r+0.1192*g+0.9505*b
    def f(t): return t**(1/3) if t>0.008856 else 7.787*t+16/116
    fx,fy,fz=f(X/0.9505),f(Y),f(Z/1.089)
    return (116*fy-16, 500*(fx-fy), 200*(fy-fz))
def sim(hexc, m):
    rgb=[lin(int(hexc[i:i+2],16)) for i in (1,3,5)]
    out=[max(0,min(1,sum(m[r][k]*rgb[k] for k in range(3)))) for r in range(3)]
    return lab(out)
def dist(a,b): return sum((x-y)**2 for x,y in zip(a,b))**0.5
pal = {
 'tab10 (the colours before)': ['#1f77b4','#d62728','#2ca02c','#9467bd','#ff7f0e'],
 'Okabe-Ito (the schemes now: direct, indirect, SMC, DAMWOOC, IAMWOOC)': ['#0072b2','#d55e00','#009e73','#cc79a7','#e69f00'],
}
for name, cols in pal.items():
    row=[]
    for kind,m in M.items():
        labs=[sim(c,m) for c in cols]
        d=min((dist(labs[i],labs[j]),i,j) for i in range(5) for j in range(i+1,5))
        row.append(f"{kind} {d[0]:.1f} ({d[1]}-{d[2]})")
    print(name+': '+'; '.join(row))
