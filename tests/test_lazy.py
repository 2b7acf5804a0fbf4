"""The packages' names imported when first used."""

import subprocess
import sys

import pytest


def test_a_name_is_imported_when_first_read_and_kept():
    code = ("import sys, tetrisdrag.analysis as A; "
            "assert 'tetrisdrag.analysis.tracers' not in sys.modules; "
            "t = A.Tracks; assert 'tetrisdrag.analysis.tracers' in sys.modules; "
            "assert vars(A)['Tracks'] is t and 'Tracks' in dir(A); print('ok')")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.stdout.strip() == "ok", out.stderr


def test_an_unknown_name_is_an_attribute_error_naming_the_package():
    import tetrisdrag
    import tetrisdrag.analysis
    with pytest.raises(AttributeError, match="module 'tetrisdrag.analysis' has no attribute"):
        tetrisdrag.analysis.no_such_name
    with pytest.raises(AttributeError, match="module 'tetrisdrag' has no attribute"):
        tetrisdrag.no_such_name
