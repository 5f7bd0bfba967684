"""Hand-written SVG plots for the benchmark reports (no plotting library
needed): svg_plot draws series of (x, y) points on log-log axes (or a
linear x), one colour per series, with a legend."""
import math

colours = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22",
           "#17becf", "#393b79", "#637939", "#8c6d31"]


def svg_plot(path, title, xlabel, ylabel, series, logx=True):
    W, H, L, R, T, B = 760, 480, 70, 190, 40, 50
    pts = [(x, y) for _, s in series for x, y in s if x > 0 and y > 0]
    if not pts: return
    fx = (lambda v: math.log10(v)) if logx else (lambda v: v)
    x0, x1 = min(fx(p[0]) for p in pts), max(fx(p[0]) for p in pts)
    y0, y1 = min(math.log10(p[1]) for p in pts), max(math.log10(p[1]) for p in pts)
    x0, x1 = math.floor(x0), math.ceil(x1) if x1 > x0 else x0 + 1
    y0, y1 = math.floor(y0), math.ceil(y1) if y1 > y0 else y0 + 1
    X = lambda v: L + (fx(v) - x0) / (x1 - x0) * (W - L - R)
    Y = lambda v: H - B - (math.log10(v) - y0) / (y1 - y0) * (H - T - B)
    o = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif" font-size="12">' % (W, H),
         '<rect width="100%" height="100%" fill="white"/>',
         '<text x="%d" y="22" font-size="15">%s</text>' % (L, title)]
    for e in range(int(y0), int(y1) + 1):
        y = H - B - (e - y0) / (y1 - y0) * (H - T - B)
        o.append('<line x1="%d" x2="%d" y1="%.1f" y2="%.1f" stroke="#ddd"/><text x="%d" y="%.1f" text-anchor="end">1e%d</text>'
                 % (L, W - R, y, y, L - 5, y + 4, e))
    if logx:
        for e in range(int(x0), int(x1) + 1):
            x = L + (e - x0) / (x1 - x0) * (W - L - R)
            o.append('<line x1="%.1f" x2="%.1f" y1="%d" y2="%d" stroke="#ddd"/><text x="%.1f" y="%d" text-anchor="middle">1e%d</text>'
                     % (x, x, T, H - B, x, H - B + 16, e))
    o.append('<text x="%d" y="%d" text-anchor="middle">%s</text>' % ((L + W - R) / 2, H - 10, xlabel))
    o.append('<text x="16" y="%d" transform="rotate(-90 16 %d)" text-anchor="middle">%s</text>' % ((T + H - B) / 2, (T + H - B) / 2, ylabel))
    for k, (name, s) in enumerate(series):
        c = colours[k % len(colours)]
        s = sorted((x, y) for x, y in s if x > 0 and y > 0)
        if logx and len(s) > 1:
            o.append('<polyline fill="none" stroke="%s" stroke-width="1.5" points="%s"/>' % (c, " ".join("%.1f,%.1f" % (X(x), Y(y)) for x, y in s)))
        for x, y in s:
            o.append('<circle cx="%.1f" cy="%.1f" r="2.5" fill="%s"/>' % (X(x), Y(y), c))
        o.append('<rect x="%d" y="%d" width="10" height="10" fill="%s"/><text x="%d" y="%d">%s</text>' % (W - R + 12, T + 18 * k, c, W - R + 27, T + 18 * k + 9, name))
    o.append("</svg>")
    open(path, "w").write("\n".join(o))
