#!/usr/bin/env python3
"""Fails if the folders of include/mintime include each other in a cycle.

    python3 tools/check_layers.py            # prints the layers, bottom first; exit 1 on a cycle

Each top-level folder of include/mintime (support/, integrators/, solvers/, ...) is one node;
the vocabulary headers directly in include/mintime (problem.hpp, solution.hpp, ...) are the
node "(vocabulary)", and the umbrella header mintime.hpp, which includes everything and is
included by nothing, is left out. A folder A depends on a folder B when a header in A includes
a header in B. The dependencies must form no cycle, so that the folders can be read, and
tested, bottom up: docs/architecture.md lists them in the order printed here.
"""
import os
import re
import sys
from collections import defaultdict

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "include", "mintime")
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.MULTILINE)
UMBRELLA = "mintime.hpp"


def node_of(relative_path):
    parts = relative_path.split("/")
    return "(vocabulary)" if len(parts) == 1 else parts[0]


def edges():
    graph = defaultdict(set)
    witness = {}
    for directory, _, files in os.walk(ROOT):
        for name in files:
            if not name.endswith(".hpp"):
                continue
            path = os.path.join(directory, name)
            source = os.path.relpath(path, ROOT).replace(os.sep, "/")
            if source == UMBRELLA:
                continue
            graph[node_of(source)]
            with open(path, encoding="utf-8") as f:
                text = f.read()
            for included in INCLUDE.findall(text):
                target_path = os.path.normpath(os.path.join(directory, included))
                if not os.path.exists(target_path):
                    continue  # a header outside the library, or one that does not exist yet
                target = os.path.relpath(target_path, ROOT).replace(os.sep, "/")
                if target.startswith(".."):
                    continue
                a, b = node_of(source), node_of(target)
                if a != b:
                    graph[a].add(b)
                    witness.setdefault((a, b), f"{source} includes {target}")
    return graph, witness


def find_cycle(graph):
    state = {}
    stack = []

    def visit(node):
        state[node] = "open"
        stack.append(node)
        for nxt in sorted(graph[node]):
            if state.get(nxt) == "open":
                return stack[stack.index(nxt):] + [nxt]
            if nxt not in state:
                found = visit(nxt)
                if found:
                    return found
        stack.pop()
        state[node] = "done"
        return None

    for node in sorted(graph):
        if node not in state:
            found = visit(node)
            if found:
                return found
    return None


def layers(graph):
    """Longest-path layering: a folder sits one above the highest folder it includes."""
    level = {}

    def depth(node):
        if node not in level:
            level[node] = 1 + max((depth(d) for d in graph[node]), default=-1)
        return level[node]

    for node in graph:
        depth(node)
    by_level = defaultdict(list)
    for node, lvl in level.items():
        by_level[lvl].append(node)
    return [sorted(by_level[lvl]) for lvl in sorted(by_level)]


def main():
    graph, witness = edges()
    cycle = find_cycle(graph)
    if cycle:
        print("check_layers: the folders of include/mintime include each other in a cycle:", file=sys.stderr)
        for a, b in zip(cycle, cycle[1:]):
            print(f"  {a} -> {b}   ({witness[(a, b)]})", file=sys.stderr)
        return 1
    for lvl, nodes in enumerate(layers(graph)):
        uses = sorted(set().union(*(graph[n] for n in nodes)))
        print(f"layer {lvl}: {', '.join(nodes)}" + (f"   (uses {', '.join(uses)})" if uses else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
