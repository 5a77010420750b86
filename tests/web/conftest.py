import os
import pathlib
import sys

import pytest

HERE = pathlib.Path(__file__).resolve().parent
# The real server process and its helpers are the end-to-end tests' (tests/e2e/e2e_support.py).
sys.path.insert(0, str(HERE.parent / "e2e"))

from e2e_support import BUILD_DIR, Server  # noqa: E402
from webdriver import ChromeDriver  # noqa: E402

ARTIFACTS = BUILD_DIR / "tests" / "web"


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    """A real server on a loopback port: one worker, one solver thread, quick progress."""
    s = Server(tmp_path_factory.mktemp("web") / "data", "--workers", "1",
               "--threads-per-job", "1", "--heartbeat-s", "1",
               "--progress-interval-s", "0.2", "--max-job-memory-mb", "1024").start()
    yield s
    s.stop()


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    """Headless Chromium through Debian's chromedriver, with a fresh profile."""
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    driver = ChromeDriver(tmp_path_factory.mktemp("chromium-profile"),
                          ARTIFACTS / "chromedriver.log").start()
    yield driver
    driver.quit()
