#!/usr/bin/env python3
"""Draws a golden beside miga's renders of its scene in several variants, and under each
render its error against the golden in units of the golden's noise: one PNG for the docs.

Needs compare.py's venv and a built miga (compare.py's header says how):
    VK_ICD_FILENAMES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json \\
        /tmp/mtsvenv/bin/python scripts/mitsuba/figure.py multi_backlit_g05 \\
        --variant render.scatter_phase='"p1"' --variant render.scatter_phase='"isotropic"' \\
        -o docs/p1-backlit.png

Top row: the golden, then each variant (the same exposure, sRGB). Bottom row, under each
variant: (miga − golden) / the golden's standard error per pixel, blue where miga is dark,
red where bright, saturating at ±10; the golden's own cell shows the noise itself, 0. Each
variant is one --variant KEY=VALUE (several separated by commas), rendered with
--supersample N per axis and box-filtered to the golden's pixels as compare.py does. The
figures of each variant go to stderr in compare.py's form.
"""

import argparse
import json
import os
import sys
import tempfile

import mitsuba as mi
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import compare  # noqa: E402  (sets the scalar_rgb variant)

SCALE = 3  # nearest-neighbour enlargement of the 96×72 goldens


def srgb(img, exposure):
    x = np.clip(img * exposure, 0.0, 1.0)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1 / 2.4) - 0.055)


def diverging(z):
    """z in units of the noise: white at 0, red for +, blue for −, full at |z| = 10."""
    t = np.clip(np.abs(z) / 10.0, 0.0, 1.0)[..., None]
    red = np.array([0.85, 0.1, 0.1])
    blue = np.array([0.1, 0.25, 0.85])
    tone = np.where(z[..., None] > 0, red, blue)
    return (1 - t) * np.ones(3) + t * tone


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("name")
    ap.add_argument("--variant", action="append", required=True, metavar="KEY=VALUE[,…]")
    ap.add_argument("--miga", default=os.path.join("target", "release", "miga"))
    ap.add_argument("--supersample", type=int, default=4)
    ap.add_argument("-o", "--output", required=True)
    args = ap.parse_args()
    with open(os.path.join(compare.FIX, "manifest.json")) as f:
        entry = {g["name"]: g for g in json.load(f)["goldens"]}[args.name]
    g = compare.read_rgb(os.path.join(compare.FIX, entry["image"]))
    e = compare.read_rgb(os.path.join(compare.FIX, entry["stderr"]))
    exposure = 1.0 / max(np.percentile(g, 99.5), 1e-6)
    top = [srgb(g, exposure)]
    bottom = [np.ones_like(g)]
    for variant in args.variant:
        sets = [s for s in variant.split(",") if s]
        with tempfile.TemporaryDirectory() as tmp:
            scene = compare.scene_for(entry, False, sets)
            m = compare.render(args.miga, scene, entry["width"], entry["height"],
                               args.supersample, tmp)
        f = compare.figures(m, g, e)
        print(f"{args.name} {variant}: bias {100 * f['bias']:+.2f}%  RMSE {f['rmse']:.5f} "
              f"= {f['rmse'] / f['noise_rmse']:.2f} x noise", file=sys.stderr)
        top.append(srgb(m, exposure))
        z = ((m - g) / np.maximum(e, 1e-12)).mean(axis=2)
        bottom.append(diverging(z))
    rows = [np.concatenate(top, axis=1), np.concatenate(bottom, axis=1)]
    img = np.concatenate(rows, axis=0)
    img = img.repeat(SCALE, axis=0).repeat(SCALE, axis=1)
    out = (np.clip(img, 0, 1) * 255 + 0.5).astype(np.uint8)
    mi.Bitmap(out, pixel_format=mi.Bitmap.PixelFormat.RGB).write(args.output)
    print(f"wrote {args.output}", file=sys.stderr)


if __name__ == "__main__":
    main()
