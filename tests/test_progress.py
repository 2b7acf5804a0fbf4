"""The progress bar: text outside a notebook, quiet when asked, hidden for short work."""

import io

from tetrisdrag.progress import in_notebook, progress_bar


def test_outside_a_notebook_the_bar_is_text(monkeypatch):
    assert not in_notebook()
    monkeypatch.setattr("sys.stderr", io.StringIO())
    bar = progress_bar(10, "work")
    bar.update(10)
    bar.close()
    assert bar.mininterval == 30.0 and not bar.leave  # stderr is not a terminal here


def test_quiet_disables_it():
    bar = progress_bar(3, "work", quiet=True)
    assert bar.disable
    bar.close()
