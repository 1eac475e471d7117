"""The report in a real headless browser, opened from disk (issue 5).

Needs Debian's chromium and chromium-driver (/usr/bin/chromium, /usr/bin/chromedriver) and
selenium. Outside CI the test skips, with the reason, when any of them is missing; in CI
(CI=true) it fails instead, so a green CI always means the page was rendered.
"""

import os
from pathlib import Path

import pytest

from railride.model.vehicle import preset
from railride.report.build import write_report
from railride.units import kmh_to_m_s

CHROMIUM = Path("/usr/bin/chromium")
CHROMEDRIVER = Path("/usr/bin/chromedriver")


def _browser_parts_or_skip():
    missing = [str(p) for p in (CHROMIUM, CHROMEDRIVER) if not p.exists()]
    try:
        import selenium  # noqa: F401
    except ImportError:
        missing.append("the Python package selenium")
    if missing:
        reason = ("headless-browser test needs " + ", ".join(missing)
                  + " (apt-get install chromium chromium-driver; pip install selenium)")
        if os.environ.get("CI") == "true":
            pytest.fail("CI=true but " + reason)
        pytest.skip(reason)


@pytest.fixture
def browser(tmp_path):
    _browser_parts_or_skip()
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = str(CHROMIUM)
    for arg in ("--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                "--disable-component-update", "--disable-sync", "--no-first-run",
                f"--user-data-dir={tmp_path / 'chromium-profile'}", "--window-size=1280,900"):
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(executable_path=str(CHROMEDRIVER)),
                              options=options)
    yield driver
    driver.quit()


def test_report_renders_from_disk_in_chromium(tmp_path, browser):
    # a short sweep keeps the test quick; the page has the same structure as the default
    result = write_report(preset(), tmp_path / "report",
                          speeds_m_s=kmh_to_m_s([60.0, 120.0, 160.0, 200.0]))
    browser.get(result.path_index.resolve().as_uri())
    images = browser.execute_script(
        "return Array.from(document.images).map(i => [i.complete, i.naturalWidth, "
        "i.naturalHeight, i.src.slice(0, 22)]);")
    assert len(images) == len(result.figures) == 7  # issue 9 added mode_contributions
    for complete, width, height, src in images:
        assert complete and width > 0 and height > 0
        assert src == "data:image/png;base64,"
    # nothing was fetched but the page itself: resource entries would list any URL loaded
    fetched = browser.execute_script(
        "return performance.getEntriesByType('resource').map(e => e.name);")
    assert [u for u in fetched if not u.startswith(("data:", "file:"))] == []
    severe = [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]
    assert severe == []
    assert browser.title == "railride report: coach"
    # an 800 px wide window: the comfort table fits and nothing scrolls sideways
    browser.set_window_size(800, 900)
    fits = browser.execute_script(
        "const t = document.querySelector('table.comfort').getBoundingClientRect();"
        "const d = document.documentElement;"
        "return [t.left >= 0, t.right <= d.clientWidth, d.scrollWidth <= d.clientWidth,"
        " t.right, d.clientWidth];")
    assert fits[:3] == [True, True, True], fits
    # full-page screenshot for a person to look at
    height = browser.execute_script("return document.documentElement.scrollHeight;")
    browser.set_window_size(1280, min(int(height) + 100, 16000))
    shot = tmp_path / "report-screenshot.png"
    assert browser.save_screenshot(str(shot))
    assert shot.stat().st_size > 10_000
    keep = os.environ.get("RAILRIDE_KEEP_SCREENSHOT")
    if keep:  # for looking at it by hand: RAILRIDE_KEEP_SCREENSHOT=/some/file.png
        Path(keep).write_bytes(shot.read_bytes())
