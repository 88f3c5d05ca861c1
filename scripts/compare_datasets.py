#!/usr/bin/env python3
"""Compares two datasets of one scenario file by file (scripts/test-aarch64.sh).

Every file but the camera images and the files that describe them (manifest.json, renderer.txt)
must be the same bytes; the camera images are compared pixel by pixel, and at most
--max-rgb-pixel-share of all pixels may differ. Prints what differs; exit 0 when within that,
1 otherwise, 2 for bad input.
"""
import argparse
import pathlib
import sys


def files(root):
    return {p.relative_to(root).as_posix(): p for p in root.rglob("*") if p.is_file()}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a", type=pathlib.Path)
    ap.add_argument("b", type=pathlib.Path)
    ap.add_argument("--max-rgb-pixel-share", type=float, default=0.0)
    args = ap.parse_args()
    for d in (args.a, args.b):
        if not (d / "manifest.json").is_file():
            print(f"compare_datasets: {d}: expected a complete dataset (manifest.json)", file=sys.stderr)
            return 2
    fa, fb = files(args.a), files(args.b)
    ok = True
    if set(fa) != set(fb):
        print("files only in one:", sorted(set(fa) ^ set(fb))[:10])
        ok = False
    described = {"manifest.json", "renderer.txt"}
    exact = [k for k in sorted(fa) if k in fb and "/rgb/" not in k and k not in described]
    differing = [k for k in exact if fa[k].read_bytes() != fb[k].read_bytes()]
    print(f"{len(exact) - len(differing)} of {len(exact)} files other than camera images the same bytes")
    for k in differing[:20]:
        print("  differs:", k)
    ok = ok and not differing
    images = [k for k in sorted(fa) if k in fb and "/rgb/" in k]
    import numpy as np
    from PIL import Image
    pixels = changed = worst = images_changed = 0
    for k in images:
        x = np.asarray(Image.open(fa[k])).astype(int)
        y = np.asarray(Image.open(fb[k])).astype(int)
        if x.shape != y.shape:
            print("  size differs:", k)
            ok = False
            continue
        d = np.abs(x - y).max(axis=-1)
        pixels += d.size
        n = int((d > 0).sum())
        changed += n
        images_changed += n > 0
        worst = max(worst, int(d.max()))
    share = changed / max(pixels, 1)
    print(f"camera images: {len(images) - images_changed} of {len(images)} the same bytes; {changed} of {pixels} "
          f"pixels differ ({share:.2e}, at most {worst} grey levels)")
    if share > args.max_rgb_pixel_share:
        print(f"  more than the allowed share {args.max_rgb_pixel_share:g}")
        ok = False
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
