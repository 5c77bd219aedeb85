"""python3 -m pmfrag_report DIR_OR_RUN.h5 [--out FILE_OR_DIR]

DIR holds summary.json (a workflow's record) or run files NAME.h5 (a plain run). Writes
report.html and report.md with their PNGs in figures/ into DIR/report/ (default) or the
--out directory; given one run file DIR/NAME.h5, the report of that run alone goes to
DIR/NAME_report/ (default); an --out ending in .html names the HTML file (the Markdown twin gets the
.md name beside it, the figures go to STEM_figures/). Exit codes: 0 written, 1 bad command
line, 4 DIR or its summary cannot be read (nothing written) or a file it names is missing
or unreadable (report written, the problems listed in it), 6 internal error."""
import argparse
import os
import sys
import time
import traceback

from . import document, html_writer, markdown_writer
from .errors import EXIT_INTERNAL, EXIT_IO, EXIT_OK, ReportError, UsageError
from .plotting import Figures
from .run_file import is_run_file
from .summary import load_summary


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # argparse exits 2; the project's table says 1
        raise UsageError(message)


def output_paths(directory, out):
    """(html path, markdown path, figure folder) for DIR and --out."""
    if out is None:
        out = os.path.join(directory, "report")
    if out.endswith(".html") or out.endswith(".htm"):
        stem = os.path.splitext(out)[0]
        return out, stem + ".md", stem + "_figures"
    return os.path.join(out, "report.html"), os.path.join(out, "report.md"), \
        os.path.join(out, "figures")


def _write(path, text):
    tmp = path + ".tmp"
    try:
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, path)
    except OSError as e:
        raise ReportError(f"cannot write {path}: {e.strerror}") from None


def make_report(directory, out=None):
    """Renders the report; returns (html path, markdown path, document)."""
    runs = None
    command = document.report_command(directory, out)
    if os.path.isfile(directory) and directory.endswith(".h5"):
        if not is_run_file(directory):
            raise ReportError(f"{directory}: not a pmfrag run file (expected a run file NAME.h5 "
                              "written by pmfrag run, or a directory)")
        runs = [os.path.basename(directory)]
        stem = os.path.splitext(runs[0])[0]
        directory = os.path.dirname(directory) or "."
        if out is None:
            out = os.path.join(directory, stem + "_report")
    elif not os.path.isdir(directory):
        raise ReportError(f"{directory}: no such directory or run file")
    html_path, md_path, fig_dir = output_paths(directory, out)
    report_dir = os.path.dirname(os.path.abspath(html_path))
    try:
        os.makedirs(report_dir, exist_ok=True)
    except OSError as e:
        raise ReportError(f"cannot create {report_dir}: {e.strerror}") from None
    summary = os.path.join(directory, "summary.json")
    if runs is None and os.path.exists(summary):
        rec = load_summary(summary)
        link = os.path.relpath(os.path.abspath(fig_dir), report_dir).replace(os.sep, "/")
        figs = Figures(fig_dir, link)
        doc = document.from_summary(rec, directory, report_dir, figs, command)
    else:
        runs = runs or document.run_files_of(directory)
        if not runs:
            raise ReportError(f"{directory}: neither a summary.json (a workflow's record) nor a "
                              "pmfrag run file NAME.h5 (a plain run directory)")
        link = os.path.relpath(os.path.abspath(fig_dir), report_dir).replace(os.sep, "/")
        figs = Figures(fig_dir, link)
        doc = document.from_run_directory(directory, report_dir, figs, runs, command)
    figs.remove_stale()
    _write(html_path, html_writer.render(doc))
    _write(md_path, markdown_writer.render(doc))
    return html_path, md_path, doc


def main(argv=None):
    ap = _Parser(prog="pmfrag report", description=__doc__.splitlines()[2])
    ap.add_argument("dir")
    ap.add_argument("--out", default=None)
    try:
        args = ap.parse_args(argv)
    except UsageError as e:
        print(f"pmfrag report: {e} (see pmfrag report --help)", file=sys.stderr)
        return e.exit_code
    start = time.monotonic()
    try:
        html, md, doc = make_report(args.dir, args.out)
    except ReportError as e:
        print(f"pmfrag report: input error: {e}", file=sys.stderr)
        return e.exit_code
    except Exception:  # a defect of the renderer, not of the input
        traceback.print_exc()
        print("pmfrag report: internal error (a defect in the renderer; please report it)",
              file=sys.stderr)
        return EXIT_INTERNAL
    nfig = sum(len(f) for f in doc.groups.values())
    print(f"report: {html}\n        {md}\n        {nfig} figures, "
          f"{time.monotonic() - start:.1f} s")
    for p in doc.problems:
        print(f"pmfrag report: problem: {p}", file=sys.stderr)
    return EXIT_IO if doc.problems else EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
