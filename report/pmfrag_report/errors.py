"""The renderer's failures and their exit codes (the table of pm/errors.hpp)."""

EXIT_OK = 0
EXIT_USAGE = 1     # bad command line
EXIT_IO = 4        # a file could not be read or written (missing DIR, bad summary.json)
EXIT_INTERNAL = 6  # a defect in the renderer


class ReportError(Exception):
    """An input the report cannot be made from: missing directory, unreadable or malformed
    summary.json, a run file that is not one. Exit code 4."""

    exit_code = EXIT_IO


class UsageError(Exception):
    exit_code = EXIT_USAGE
