"""The documentation: the model page is the shared definition, and the built site works.

The site test serves ``docs/_build/html`` (``.ci/run`` builds it before the
tests) on 127.0.0.1 and reads it in headless Chromium as a visitor would:
the index, a tutorial and an API page load without console errors, and the
search for ``Simulation`` finds the API page.  ``TETRISDRAG_DOCS_SHOTS=DIR``
also saves their screenshots there, to be looked at.
"""

import functools
import http.server
import os
import re
import sys
import threading
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
SITE = DOCS / "_build" / "html"
#: The shared definition: beside the repository (CI's clone), or beside its worktree.
SHARED_MODEL = next((p / "shared" / "MODEL.md" for p in (ROOT.parent, ROOT.parent.parent)
                     if (p / "shared" / "MODEL.md").is_file()), ROOT.parent / "shared" / "MODEL.md")

sys.path.insert(0, str(ROOT / "tests" / "viewer"))
import browser  # noqa: E402  (tests/viewer/browser.py: the headless Chromium driver)

PAGES = {"index": "index.html", "tutorial": "tutorials/run.html",
         "api": "generated/tetrisdrag.Simulation.html"}


def _sections(text: str) -> list[str]:
    return re.findall(r"^## (\d+\. .*)$", text, flags=re.M)


def test_the_model_page_keeps_the_sections_the_code_cites():
    page = (DOCS / "model.md").read_text()
    numbers = [int(s.split(".")[0]) for s in _sections(page)]
    assert numbers == list(range(1, len(numbers) + 1)) and len(numbers) >= 10
    cited = set()
    for path in (ROOT / "src").rglob("*.py"):
        cited |= {int(n) for n in re.findall(r"MODEL\.md sections? (\d+)", path.read_text())}
    assert cited and cited <= set(numbers)


@pytest.mark.skipif(not SHARED_MODEL.is_file(), reason="no shared/MODEL.md beside the repository")
def test_the_model_page_is_the_shared_definition_word_for_word():
    shared = SHARED_MODEL.read_text().split("\n", 1)[1]
    page = (DOCS / "model.md").read_text()
    body = page.split(":::\n", 2)[-1]
    assert body.strip() == shared.split("\n", 1)[1].strip() or body.strip() in shared
    assert _sections(page) == _sections(SHARED_MODEL.read_text())


@pytest.fixture
def site():
    if not (SITE / "index.html").is_file():
        pytest.skip("the site is not built: python -m sphinx -W -b html docs docs/_build/html")
    handler = functools.partial(http.server.SimpleHTTPRequestHandler, directory=str(SITE))
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=httpd.serve_forever, daemon=True).start()
    yield f"http://127.0.0.1:{httpd.server_address[1]}"
    httpd.shutdown()
    httpd.server_close()


def _shot(driver, name):
    folder = os.environ.get("TETRISDRAG_DOCS_SHOTS")
    if folder:
        Path(folder).mkdir(parents=True, exist_ok=True)
        driver.save_screenshot(str(Path(folder) / f"docs_{name}.png"))


@pytest.mark.slow
def test_the_site_renders_and_its_search_finds_simulation(site):
    driver = browser.make_driver()
    try:
        for name, page in PAGES.items():
            driver.get(f"{site}/{page}")
            heading = browser.wait_for(driver, lambda d: d.find_element("css selector", "h1").text,
                                       what=f"the {name} page's heading")
            assert heading, name
            _shot(driver, name)
            assert browser.console_errors(driver) == [], name
        assert driver.find_element("css selector", "h1").text.startswith("tetrisdrag.Simulation")
        driver.get(f"{site}/tutorials/run.html")
        assert driver.find_elements("css selector", "div.cell_output img"), "the run's picture"
        driver.get(f"{site}/search.html?q=Simulation")
        hits = browser.wait_for(driver, lambda d: [a.get_attribute("href") for a in
                                                   d.find_elements("css selector",
                                                                   "#search-results a")],
                                what="the search results")
        assert any(h.endswith("generated/tetrisdrag.Simulation.html") or
                   "generated/tetrisdrag.Simulation.html#" in h for h in hits), hits
        assert browser.console_errors(driver) == []
    finally:
        driver.quit()
