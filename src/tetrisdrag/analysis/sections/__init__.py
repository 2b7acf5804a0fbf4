"""One function per section of :class:`~tetrisdrag.analysis.report.AnalysisResults`.

Each takes the :class:`~.context.Context` of the analysis (the selected
runs, the config, the depth windows once the history section has set them,
the notes) and returns the section's dict of plain values, or None when the
data do not support it (with a note saying why).
"""
