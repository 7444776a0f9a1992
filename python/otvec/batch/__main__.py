"""python3 -m otvec.batch INPUT... -O DIR [-f FORMAT]... [--scheduler ADDRESS] [--workers N] [-- OTVEC OPTIONS]

Exit codes as the command line's: 0 all done, 1 usage error, 2 some inputs failed."""

import argparse
import sys

import otvec
from otvec import batch


def otvec_options(args):
    """`--tolerance 0.5 --invert --levels 200,50` -> {"tolerance": "0.5", "invert": True, ...}."""
    flags = set(otvec._otvec.flag_names())
    out, i = {}, 0
    while i < len(args):
        a = args[i]
        if not a.startswith("--"):
            raise ValueError("'%s': expected an otvec option (--name value)" % a)
        name, eq, value = a[2:].partition("=")
        if not eq:
            if name in flags:
                value = True
            elif i + 1 < len(args):
                i += 1
                value = args[i]
            else:
                raise ValueError("--%s needs a value" % name)
        out[name.replace("-", "_")] = value
        i += 1
    return out


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    own = []
    if "--" in argv:
        at = argv.index("--")
        argv, own = argv[:at], argv[at + 1:]
    parser = argparse.ArgumentParser(prog="python3 -m otvec.batch",
                                     description="Vectorize many images on a Dask cluster (restartable).",
                                     epilog="otvec's own options go after '--', as on its command line.")
    parser.add_argument("inputs", nargs="+", help="images, or folders of images")
    parser.add_argument("-O", "--output-dir", required=True, help="where <stem>.<format> goes (made if missing)")
    parser.add_argument("-f", "--format", action="append", help="svg (default) pdf ps eps png txt json dxf; repeatable")
    parser.add_argument("--scheduler", help="a Dask scheduler's address (default: a local cluster here)")
    parser.add_argument("--workers", type=int, help="worker processes of the local cluster (default: the cores)")
    parser.add_argument("--in-flight", type=int, help="tasks submitted at once, topped up as they end "
                        "(default: 16 a worker thread, at least 32)")
    parser.add_argument("-q", "--quiet", action="store_true", help="no progress")
    a = parser.parse_args(argv)
    if a.in_flight is not None and a.in_flight < 1:
        parser.error("--in-flight must be at least 1")
    try:
        options = otvec_options(own)
        client = a.scheduler
        if client is None and a.workers:
            from dask.distributed import Client, LocalCluster

            client = Client(LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True,
                                         dashboard_address=":0"))
        report = batch.run(a.inputs, a.output_dir, client=client, formats=a.format or ["svg"],
                           progress=not a.quiet, in_flight=a.in_flight, **options)
    except (TypeError, ValueError) as e:
        sys.stderr.write("otvec batch: %s\n" % e)
        return 1
    for path, error in report.failed:
        sys.stderr.write("otvec batch: %s\n" % error)
    sys.stderr.write("otvec batch: %s\n" % repr(report).strip("<>").split(": ", 1)[1])
    return 2 if report.failed else 0


if __name__ == "__main__":
    sys.exit(main())
