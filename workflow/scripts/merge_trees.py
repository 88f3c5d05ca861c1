#!/usr/bin/env python3
"""The study's results tree for `vilivo dashboard` and the paper page: every cell's own tree
(<cell>/<scenario>/<mode>/<run>/) linked into one RESULTS/<scenario>/<mode>/<run>/ by relative
symlinks (made again each time; nothing is copied). Two cells with the same scenario/mode/run is
an error."""
import os
import sys


def main(argv):
    if len(argv) < 2:
        sys.exit("usage: merge_trees.py RESULTS CELL_TREE...")
    root, trees = argv[0], argv[1:]
    def folders(path):  # sub-folders, without Snakemake's .snakemake_timestamp and other dot files
        return sorted(d for d in os.listdir(path) if not d.startswith(".") and os.path.isdir(os.path.join(path, d)))

    links = {}
    for tree in trees:
        for scenario in folders(tree):
            for mode in folders(os.path.join(tree, scenario)):
                for run in folders(os.path.join(tree, scenario, mode)):
                    key = (scenario, mode, run)
                    if key in links:
                        sys.exit("merge_trees: %s/%s/%s in both %s and %s" % (scenario, mode, run, links[key], tree))
                    links[key] = os.path.join(tree, scenario, mode, run)
    for (scenario, mode, run), target in links.items():
        d = os.path.join(root, scenario, mode)
        os.makedirs(d, exist_ok=True)
        link = os.path.join(d, run)
        rel = os.path.relpath(target, d)
        if os.path.islink(link):
            if os.readlink(link) == rel:
                continue
            os.unlink(link)
        elif os.path.exists(link):
            sys.exit("merge_trees: %s exists and is not a link" % link)
        os.symlink(rel, link)
    print("%s: %d runs from %d cells" % (root, len(links), len(trees)))


if __name__ == "__main__":
    main(sys.argv[1:])
