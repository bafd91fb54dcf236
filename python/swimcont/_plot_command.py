"""`swimcont plot FOLDER [options]` (apps/plot_command.cpp runs `python3 -m swimcont._plot_command`):
every figure of the folder through swimcont.plot.figures (docs/plotting.md).

Exit status: 0 success, 1 failure (matplotlib missing, unreadable data), 2 usage (no such
folder, not a swimcont output folder, unknown --y column or --measure)."""
import argparse
import sys

EXIT_FAILURE = 1
EXIT_USAGE = 2


def fail(message, status=EXIT_FAILURE):
    print("error: " + message, file=sys.stderr)
    sys.exit(status)


def warn(message):
    print("warning: " + message, file=sys.stderr)


def parse_arguments(argv):
    parser = argparse.ArgumentParser(prog="swimcont plot", description="figures of a swimcont output folder")
    parser.add_argument("folder", help="output folder of a swimcont run")
    parser.add_argument("--output", help="folder for the figures (default FOLDER/figures)")
    parser.add_argument("--format", default="png,svg", help="comma-separated: png, svg, pdf (default png,svg)")
    parser.add_argument("--y", default="", help="continue: comma-separated columns of branches.csv")
    parser.add_argument("--measure", default=None, help="sweep: the measure of the atlas map")
    scale = parser.add_mutually_exclusive_group()
    scale.add_argument("--logx", dest="logx", action="store_const", const=True, default=None)
    scale.add_argument("--linx", dest="logx", action="store_const", const=False)
    parser.add_argument("--no-animation", dest="animation", action="store_false")
    parser.add_argument("--quiet", action="store_true")
    options = parser.parse_args(argv)
    options.formats = [f.strip().lower() for f in options.format.split(",") if f.strip()]
    bad = [f for f in options.formats if f not in ("png", "svg", "pdf")]
    if bad or not options.formats:
        parser.error("--format: choose from png, svg, pdf (got '%s')" % options.format)
    options.y = [y.strip() for y in options.y.split(",") if y.strip()]
    return options


def main(argv):
    options = parse_arguments(argv)
    try:
        import matplotlib
        matplotlib.use("Agg")  # headless: files only
        import numpy  # noqa: F401
    except ImportError as error:
        fail("swimcont plot needs matplotlib (and numpy) for %s, which cannot import them (%s).\n"
             "Install Debian's package: sudo apt-get install python3-matplotlib\n"
             "(or point SWIMCONT_PYTHON at a Python that has matplotlib)" % (sys.executable, error))
    from . import plot
    from ._files import DataError
    from .errors import SwimcontError
    from .plot.files import PlotUsageError
    from .read import FolderError, read_manifest
    try:
        manifest = read_manifest(options.folder)
        status = manifest.get("status")
        if status not in (None, "completed"):
            warn("the run's status is '%s': plotting what it saved" % status)
        plot.figures(options.folder, options.output, formats=options.formats, y=options.y, logx=options.logx,
                     measure=options.measure, animation=options.animation, quiet=options.quiet, warn=warn)
    except (FileNotFoundError, FolderError, PlotUsageError) as error:
        fail(str(error), EXIT_USAGE)
    except (DataError, SwimcontError) as error:
        fail(str(error))
    except (OSError, ValueError, KeyError, IndexError, TypeError, AttributeError) as error:
        fail("cannot plot '%s': %s: %s" % (options.folder, type(error).__name__, error))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
