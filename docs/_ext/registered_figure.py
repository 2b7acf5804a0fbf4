"""The ``registered-figure`` directive: a figure the analysis draws, with its registered caption.

The caption is the figure's own (:meth:`tetrisdrag.analysis.study.Figure.caption_for`,
the figure found by the picture's file name among the registry's), stated for
the config of the analysis that drew it: ``config.json`` beside the picture
(the ``config`` of that run's ``analysis.json``), so that the page says the
level and the interval kind the run used, never a copy of them.

.. code-block:: md

    ```{registered-figure} quick/study_speed.png
    ```
"""

import json
from pathlib import Path

from docutils import nodes
from docutils.parsers.rst import Directive

from tetrisdrag.analysis.config import AnalysisConfig
from tetrisdrag.analysis.registry import figures


def caption_of(picture: Path) -> str:
    """The registered caption of ``picture`` under the config in ``config.json`` beside it."""
    spec = {f.stem: f for _, f in figures()}.get(picture.stem)
    if spec is None:
        raise ValueError(f"{picture.name}: no registered figure {picture.stem!r}")
    config = picture.parent / "config.json"
    if not config.is_file():
        raise ValueError(f"{picture.name}: no {config.name} beside it (the config of the "
                         f"analysis that drew it)")
    return spec.caption_for(AnalysisConfig.from_dict(json.loads(config.read_text())))


class RegisteredFigure(Directive):
    required_arguments = 1

    def run(self):
        env = self.state.document.settings.env
        rel, path = env.relfn2path(self.arguments[0])
        env.note_dependency(str(Path(rel).parent / "config.json"))
        try:
            caption = caption_of(Path(path))
        except ValueError as e:
            raise self.error(str(e)) from None
        figure = nodes.figure()
        figure += nodes.image(uri=self.arguments[0], alt=caption)
        figure += nodes.caption(text=caption[0].upper() + caption[1:])
        return [figure]


def setup(app):
    app.add_directive("registered-figure", RegisteredFigure)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
