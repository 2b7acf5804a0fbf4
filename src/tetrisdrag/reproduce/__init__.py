"""Reproduce the paper's claims: the presets, the pipeline, the runtime estimate, the report.

:mod:`.presets` sizes the registry's studies into sweeps, :mod:`.pipeline`
runs them and the analysis and draws the figures, :mod:`.estimate` scales
the measured run times to another preset and :mod:`.report` writes the
Markdown.
"""

from .estimate import estimate_runtime, target_files
from .pipeline import publish_study, report_runs, reproduce, run_sweeps
from .presets import PRESETS, Preset, ReproduceError, preset
from .report import VERSIONS, render_report, versions

__all__ = ["PRESETS", "Preset", "ReproduceError", "VERSIONS", "estimate_runtime", "preset",
           "publish_study", "render_report", "report_runs", "reproduce", "run_sweeps", "target_files", "versions"]
