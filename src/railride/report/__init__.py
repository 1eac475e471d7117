"""The report stage: compute a vehicle's ride report, then write it as a folder.

:func:`compute_report` returns a :class:`Report` (every number and figure result, no
file); :meth:`Report.write` writes it; :func:`write_report` does both.
"""

from railride.report.build import Report, ReportFigure, ReportResult, compute_report, write_report

__all__ = ["Report", "ReportFigure", "ReportResult", "compute_report", "write_report"]
