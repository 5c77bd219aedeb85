"""pmfrag_report: renders a pmfrag output directory as an HTML report and a Markdown twin.

A directory written by a workflow holds summary.json (schema "pmfrag-report-1", written by
validation::write_summary; doc/report.md); a plain run directory holds NAME.h5 run files
(doc/output.md). Entry point: ``/usr/bin/python3 -m pmfrag_report DIR [--out FILE_OR_DIR]``
(what ``pmfrag report`` runs).
"""

SCHEMA = "pmfrag-report-1"
