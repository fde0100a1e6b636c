"""The reports in a real browser: headless Chromium (Debian's ``chromium`` and ``chromium-driver``,
installed by ``.ci/run``; nothing is downloaded) opens each page from the disk with no network,
and every figure, table and the interactive 3-D trajectory must render with no console error.
A screenshot of each page is kept in ``test-artifacts/``."""

import os
import shutil
import time
from pathlib import Path

import pytest

import airshipsim
from airshipsim.studies.spec import Random, SweepSpec

ARTIFACTS = Path(__file__).resolve().parents[1] / "test-artifacts"
CHROMIUM, DRIVER = shutil.which("chromium"), shutil.which("chromedriver")


@pytest.fixture(scope="module")
def browser():
    if not (CHROMIUM and DRIVER):
        if os.environ.get("CI"):
            pytest.fail("CI must install Debian's chromium and chromium-driver (see .ci/run)")
        pytest.skip("no chromium / chromedriver on this machine (apt-get install chromium chromium-driver)")
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for argument in ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage", "--window-size=1400,1000",
                     "--use-angle=swiftshader", "--enable-unsafe-swiftshader",  # WebGL on the CPU for plotly's 3-D
                     "--proxy-server=127.0.0.1:9", "--proxy-bypass-list=<-loopback>"):  # no network: a page that
        options.add_argument(argument)  # needed one would fail to load its script and log an error
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(DRIVER), options=options)
    yield driver
    driver.quit()


def check_page(driver, page: Path, name: str, images: int, tables: int, trajectory: bool = True):
    driver.get(page.resolve().as_uri())
    for _ in range(100):  # plotly draws after the page's load
        if driver.execute_script("const g = document.getElementById('trajectory-3d'); return !!(g && g._fullLayout)"):
            break
        time.sleep(0.1)
    rendered = driver.execute_script("return Array.from(document.images).map(i => i.complete && i.naturalWidth > 0)")
    assert len(rendered) >= images and all(rendered), rendered
    rows = driver.execute_script("return Array.from(document.querySelectorAll('table')).map(t => t.rows.length)")
    assert len(rows) >= tables and all(r > 1 for r in rows), rows
    if trajectory:
        traces = driver.execute_script("const g = document.getElementById('trajectory-3d'); "
                                       "return g && g._fullData ? g._fullData.length : 0")
        assert traces >= 3  # the reference, a path, its attitude cones
        assert driver.execute_script("return document.querySelectorAll('#trajectory-3d canvas').length") >= 1
    errors = [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]
    assert not errors, errors
    ARTIFACTS.mkdir(exist_ok=True)
    driver.save_screenshot(str(ARTIFACTS / f"{name}.png"))


def test_the_reproduction_report_renders_in_chromium(browser, quick):
    out, _, _ = quick
    check_page(browser, out / "report.html", "reproduce-report", images=10, tables=2)


def test_the_sweep_report_renders_in_chromium(browser, tmp_path):
    spec = SweepSpec(name="browser", scenario="positioning-actual", controllers=["bs", "bsmc"], seed=1,
                     set={"simulation.duration": 20.0}, random=Random(count=2))
    airshipsim.sweep(spec, out=tmp_path, workers=1, progress=False)
    check_page(browser, tmp_path / "report.html", "sweep-report", images=1, tables=3)


def test_the_tuning_report_renders_in_chromium(browser, tmp_path):
    """History, importances and validation figures, the gains and validation tables."""
    airshipsim.tune("positioning-actual", "bsmc", 4, [1, 2], tmp_path, validate_seeds=[9, 10], workers=1,
                    overrides={"simulation.duration": 8.0}, progress=False, say=lambda *_: None)
    check_page(browser, tmp_path / "report.html", "tune-report", images=3, tables=2, trajectory=False)
