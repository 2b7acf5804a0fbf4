"""The ``claims`` directive: the paper's claims, rules and verdicts from a claims.json.

``reproduce`` writes ``claims.json`` (one object per claim: ``key``,
``claim``, ``paper``, ``verdict``, ``rule``, ``measured``, ``interval``);
the directive renders each as a section, so the page shows the rule texts
the analysis generated from its own thresholds, never a copy of them.

Each line of the directive's content, ``key: picture``, shows that picture
(a path relative to the page) under the claim of that key.

.. code-block:: md

    ```{claims} full/claims.json
    collapse: full/study_similar_collapse.png
    ```
"""

import json
from pathlib import Path

from docutils import nodes
from docutils.parsers.rst import Directive

#: The fields shown for each claim, in order, with their labels.
FIELDS = (("paper", "The paper says"), ("verdict", "Verdict"), ("rule", "Rule"),
          ("measured", "Measured"), ("interval", "Interval"))


class ClaimsDirective(Directive):
    required_arguments = 1
    has_content = True

    def run(self):
        env = self.state.document.settings.env
        rel, path = env.relfn2path(self.arguments[0])
        env.note_dependency(rel)
        rows = json.loads(Path(path).read_text())
        pictures = {}
        for line in self.content:
            key, _, picture = line.partition(":")
            pictures.setdefault(key.strip(), []).append(picture.strip())
        unknown = set(pictures) - {row["key"] for row in rows}
        if unknown:
            raise self.error(f"no claim {sorted(unknown)[0]!r} in {self.arguments[0]}")
        return [self._claim(row, pictures.get(row["key"], [])) for row in rows]

    def _claim(self, row, pictures):
        section = nodes.section(ids=[f"claim-{row['key']}"])
        section += nodes.title(text=f"{row['claim']} ({row['key']})")
        items = nodes.field_list()
        for key, label in FIELDS:
            if row.get(key):
                field = nodes.field()
                field += nodes.field_name(text=label)
                field += nodes.field_body("", nodes.paragraph(text=str(row[key])))
                items += field
        section += items
        for picture in pictures:
            section += nodes.image(uri=picture, alt=f"the figure of the claim {row['claim']}")
        return section


def setup(app):
    app.add_directive("claims", ClaimsDirective)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
