"""Every test's header cache in a directory of the session's own, never the user's."""

import os
import tempfile


def pytest_configure(config):
    os.environ["TETRISDRAG_CACHE"] = tempfile.mkdtemp(prefix="tetrisdrag-cache-")
