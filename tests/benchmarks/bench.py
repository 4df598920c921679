#!/usr/bin/env python3
"""The Python side of tests/benchmarks/run.sh: the peer eigensolvers, the analysis of what
a benchmark left in run.sh's work directory, and the plots.

    /usr/bin/python3 tests/benchmarks/bench.py SUBCOMMAND ARGS...   (-h for the list)

A *-point subcommand appends one line to a sweep table; a *-summary one writes the plot
and prints the text run.sh puts into the RESULTS.md row.
"""
import argparse
import importlib
import os
import sys

# Run from the source tree: no __pycache__ beside the modules.
sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

# name: (module.function, help, positional arguments). Modules are imported on demand,
# so a per-run call does not pay for scipy or matplotlib.
SUBCOMMANDS = {
    "blas": ("common.blas", "BLAS/LAPACK library of `jamvib info` JSON on stdin", ()),
    "peer-eigen": ("peer_eigen.solve", "numpy/scipy eigensolver on a matrix jamvib exported; prints seconds",
                   ("matrix_file", "kind", "k?")),
    "modes-agreement": ("modes.agreement", "eigenvalue agreement of jamvib and a peer",
                        ("ours", "peer", "skip")),
    "timestep-point": ("timestep.point", "one (dt, seed) protocol run of the timestep sweep",
                       ("sweep", "run", "densest", "fraction", "dt", "seed", "seconds")),
    "timestep-summary": ("timestep.summary", "timestep sweep: plot and row text", ("sweep", "plot")),
    "tolerance-point": ("tolerance.point", "one --tol run against the dense eigenvalues",
                        ("sweep", "work", "method", "tol", "reference", "seconds")),
    "tolerance-summary": ("tolerance.summary", "tolerance sweep: plot, table and Pareto front",
                          ("sweep", "plot", "dense_seconds")),
    "dos-point": ("dos.point", "one DOS run against the dense histogram",
                  ("sweep", "work", "label", "moments", "probes", "seconds", "reference")),
    "dos-summary": ("dos.summary", "DOS sweep: plot and row text", ("sweep", "plot", "dense_seconds")),
    "big-table": ("tables.write", "a `jamvib modes` or `structure` table of ROWS frames under TEMPLATE's header",
                  ("kind", "template", "output", "rows")),
}


def main(argv=None):
    parser = argparse.ArgumentParser(prog="bench.py", description=__doc__.split("\n\n")[0])
    commands = parser.add_subparsers(dest="command", required=True, metavar="SUBCOMMAND")
    for name, (_, text, arguments) in SUBCOMMANDS.items():
        command = commands.add_parser(name, help=text, description=text)
        for argument in arguments:
            if argument.endswith("?"):
                command.add_argument(argument[:-1], nargs="?", metavar=argument[:-1].upper())
            else:
                command.add_argument(argument, metavar=argument.upper())
    args = vars(parser.parse_args(argv))
    module, function = SUBCOMMANDS[args.pop("command")][0].split(".")
    target = getattr(importlib.import_module(module), function)
    result = target(**args)
    if result is not None:
        print(result)


if __name__ == "__main__":
    main()
